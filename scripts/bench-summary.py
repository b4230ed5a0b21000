#!/usr/bin/env python3
"""Summarises irpos-bench JSON: the median of each benchmark over its repetitions, the speed-up
of the vision pipeline over the paper's OpenCV chain and its cost against the memory floor
(floor_read_frame: every pixel of the same frames read once), all from the same run.

    taskset -c 0 build/bin/irpos-bench --benchmark_format=json --benchmark_repetitions=9 \\
        > bench.json && scripts/bench-summary.py bench.json
"""
import json
import statistics
import sys


def main(path: str) -> int:
    with open(path, encoding="utf-8") as f:
        data = json.load(f)
    times: dict[str, list[float]] = {}
    cpu: dict[str, list[float]] = {}
    scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}
    for b in data["benchmarks"]:
        if b.get("run_type") != "iteration":
            continue
        times.setdefault(b["run_name"], []).append(b["real_time"] * scale[b["time_unit"]])
        cpu.setdefault(b["run_name"], []).append(b["cpu_time"] * scale[b["time_unit"]])
    if not times:
        print(f"{path}: no benchmark iterations (run with --benchmark_format=json)", file=sys.stderr)
        return 1
    median = {name: statistics.median(v) for name, v in times.items()}
    # CPU time beside the wall time: on a shared machine the wall time also holds the time the
    # process waited for its core.
    print("| benchmark | median µs | median CPU µs | runs |")
    print("|---|---:|---:|---:|")
    for name, m in median.items():
        print(f"| {name} | {m:.1f} | {statistics.median(cpu[name]):.1f} | {len(times[name])} |")
    # Each ratio from the wall times and, in brackets, from the CPU times: on a loaded machine the
    # wall time is mostly waiting for the core, and the CPU ratio is what an idle core would show.
    median_cpu = {name: statistics.median(v) for name, v in cpu.items()}
    base = median.get("baseline_paper_opencv")
    pipelines = ("pipeline_full_search", "pipeline_tracking", "pipeline_full_search_distractors")
    if base:
        print()
        for name in pipelines:
            if name in median:
                print(f"{name}: {base / median[name]:.2f}x faster than baseline_paper_opencv "
                      f"(CPU: {median_cpu['baseline_paper_opencv'] / median_cpu[name]:.2f}x)")
    floor = median.get("floor_read_frame")
    if floor:
        print()
        for name in pipelines + ("stage_threshold", "stage_threshold_distractors"):
            if name in median:
                print(f"{name} / floor_read_frame: {median[name] / floor:.2f}x "
                      f"(CPU: {median_cpu[name] / median_cpu['floor_read_frame']:.2f}x)")
    full = median.get("pipeline_full_search")
    if full and "pipeline_full_search_distractors" in median:
        print()
        print("pipeline_full_search_distractors / pipeline_full_search: "
              f"{median['pipeline_full_search_distractors'] / full:.2f}x (CPU: "
              f"{median_cpu['pipeline_full_search_distractors'] / median_cpu['pipeline_full_search']:.2f}x)")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
