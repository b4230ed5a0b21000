#!/usr/bin/python3
"""Scores irpos on the independent renderer's replay folders (tests/external_render/README.md).

Runs build/bin/irpos-eval once over the folders, with the installation's calibration flight
(--photometry-from) and the emitted calibration (--calibration), and reports per folder: frames,
frames where a fix is expected, valid %, wrong fixes (irpos-eval's own rule: a valid fix whose 3-D
error exceeds 5 % of the camera's range from the tripod), RMS error in % of range per range group.
Optionally renders the folders first (--render) and fails (exit 1) on wrong fixes in the folders
named by --strict.
"""

import argparse
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import xrender  # noqa: E402


def run_eval(eval_bin, root, folders, calibration_flight, dumps, extra, unlearned=False):
    cal = os.path.join(root, calibration_flight)
    cmd = [eval_bin, "--json", "-q", "--calibration", os.path.join(cal, "calibration.yaml"),
           "--photometry-from", "none" if unlearned else cal, "--dump-wrong", dumps + ".wrong.txt",
           "--dump-missed", dumps + ".missed.txt"] + extra
    for f in folders:
        cmd += ["--dir", os.path.join(root, f)]
    print("score: " + " ".join(cmd), file=sys.stderr, flush=True)
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.stderr.write(p.stderr)
        raise SystemExit(f"score: irpos-eval exited {p.returncode}")
    for line in p.stderr.splitlines():
        if "photometry" in line:
            print("score: " + line, file=sys.stderr)
    return json.loads(p.stdout)


def summarise(report, root, folders):
    """Per folder: totals over its range groups, and the per-group rows."""
    by = {}
    for row in report["scenarios"]:
        name = os.path.basename(os.path.normpath(row["name"]))
        by.setdefault(name, []).append(row)
    out = {}
    for f in folders:
        rows = by.get(f, [])
        frames = sum(r["frames"] for r in rows)
        expected = sum(r["expected_frames"] for r in rows)
        valid = sum(r["valid"] for r in rows)
        valid_u = sum(r["valid_unexpected"] for r in rows)
        wrong = sum(r["wrong"] for r in rows)
        n = valid + valid_u
        sq = sum((r["valid"] + r["valid_unexpected"]) * r["rms_error_pct"] ** 2 for r in rows)
        groups = {r["distance_m"]: r for r in rows}
        out[f] = {"frames": frames, "expected": expected, "valid": valid,
                  "valid_unexpected": valid_u, "wrong": wrong,
                  "valid_pct": 100.0 * valid / expected if expected else float("nan"),
                  "rms_pct": math.sqrt(sq / n) if n else float("nan"),
                  "max_error_m": max([r["max_error_m"] for r in rows] or [0.0]),
                  "groups": {g: {"expected": r["expected_frames"], "valid": r["valid"],
                                 "wrong": r["wrong"], "rms_pct": r["rms_error_pct"]}
                             for g, r in sorted(groups.items())}}
    return out


def table(summary, seed):
    lines = [f"seed {seed}", "",
             "| folder | frames | fix expected | valid % | valid, not expected | wrong | RMS % of range | max error m |",
             "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for f, s in summary.items():
        lines.append(f"| {f} | {s['frames']} | {s['expected']} | {s['valid_pct']:.1f} | "
                     f"{s['valid_unexpected']} | {s['wrong']} | {s['rms_pct']:.2f} | {s['max_error_m']:.2f} |")
    groups = sorted({g for s in summary.values() for g in s["groups"]})
    lines += ["", "RMS error in % of range (valid fixes, all folders but the calibration flight) "
              "per range group:", "",
              "| folder | " + " | ".join(f"{g:g} m" for g in groups) + " |",
              "|---|" + "---:|" * len(groups)]
    for f, s in summary.items():
        cells = []
        for g in groups:
            r = s["groups"].get(g)
            cells.append("" if not r or (r["valid"] == 0) else f"{r['rms_pct']:.2f}")
        lines.append(f"| {f} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--eval", default=os.path.join(HERE, "..", "..", "build", "bin", "irpos-eval"),
                    help="irpos-eval binary")
    ap.add_argument("--root", required=True, help="folder holding one replay folder per flight")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--folders", nargs="*", default=None,
                    help="flights to score (default: all but the calibration flights); the folder "
                         "is ROOT/FLIGHT+SUFFIX")
    ap.add_argument("--calibration-flight", default="calibration")
    ap.add_argument("--render", action="store_true", help="render the folders first")
    ap.add_argument("--render-calibration", action="store_true",
                    help="render the calibration flight first")
    ap.add_argument("--frames", type=int, default=0, help="with --render: frames per folder (0: all)")
    ap.add_argument("--calibration-frames", type=int, default=0,
                    help="with --render-calibration: frames of the calibration flight (0: all)")
    ap.add_argument("--calibration-stride", type=int, default=1,
                    help="with --render-calibration: every n-th frame of the calibration flight")
    ap.add_argument("--stride", type=int, default=1, help="with --render: every n-th frame")
    ap.add_argument("--lab", choices=xrender.LABS, default="sunny", help="with --render: the lab")
    ap.add_argument("--suffix", default="",
                    help="folder = flight + suffix (e.g. _blinds); the calibration flight has none")
    ap.add_argument("--strict", nargs="*", default=[],
                    help="flights where any wrong fix fails (exit 1)")
    ap.add_argument("--max-wrong", type=int, default=None,
                    help="fail (exit 1) when all folders together give more wrong fixes than this "
                         "(a ratchet for folders with known wrong fixes, FINDINGS.md)")
    ap.add_argument("--json-out", help="write the summary as JSON here")
    ap.add_argument("--dump-prefix", help="irpos-eval's dumps: PREFIX.wrong.txt, PREFIX.missed.txt "
                                          "(default ROOT/dump)")
    ap.add_argument("--eval-arg", action="append", default=[], help="extra irpos-eval argument")
    ap.add_argument("--unlearned", action="store_true",
                    help="learn no photometry (irpos-eval --photometry-from none): a service "
                         "started without its state file; the calibration flight still gives "
                         "the camera file")
    a = ap.parse_args()
    flights = a.folders if a.folders else [f for f in xrender.FLIGHTS if not f.startswith("calibration")]
    folders = [f + a.suffix for f in flights]
    if a.render_calibration:
        xrender.render_folder(a.calibration_flight, os.path.join(a.root, a.calibration_flight), a.seed,
                              a.calibration_frames, a.calibration_stride, 0, True)
    if a.render:
        for fl, f in zip(flights, folders):
            xrender.render_folder(fl, os.path.join(a.root, f), a.seed, a.frames, a.stride, 0, True, a.lab)
    report = run_eval(os.path.abspath(a.eval), a.root, folders, a.calibration_flight,
                      a.dump_prefix or os.path.join(a.root, "dump"), a.eval_arg, a.unlearned)
    summary = summarise(report, a.root, folders)
    print(table(summary, a.seed))
    if a.json_out:
        with open(a.json_out, "w") as f:
            json.dump(summary, f, indent=1, default=str)
    bad = [f + a.suffix for f in a.strict if summary.get(f + a.suffix, {}).get("wrong", 0) > 0]
    for f in folders:
        if summary[f]["wrong"]:
            print(f"score: {f}: {summary[f]['wrong']} wrong fix(es); see "
                  f"{a.dump_prefix or os.path.join(a.root, 'dump')}.wrong.txt",
                  file=sys.stderr)
    total = sum(s["wrong"] for s in summary.values())
    print(f"score: {total} wrong fix(es) in all", file=sys.stderr)
    if bad:
        print("score: FAIL: wrong fixes in " + ", ".join(bad), file=sys.stderr)
        return 1
    if a.max_wrong is not None and total > a.max_wrong:
        print(f"score: FAIL: {total} wrong fixes, more than --max-wrong {a.max_wrong}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
