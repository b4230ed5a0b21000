#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz) with Debian's clang into build-asan/ (the folder of
# scripts/sanitize.sh asan: the same ASan + UBSan + coverage objects, so after an asan run only the
# fuzz targets themselves are compiled) and runs each for a fixed time from its seed corpus
# (tests/fuzz/corpus/<target>/). A crash, leak, sanitizer report or timeout fails the run and
# leaves the input in build-asan/findings/<target>/; docs/fuzzing.md says how to minimise it and
# keep it.
# Usage: scripts/fuzz.sh [seconds-per-target] [target...]   (default 30 s, every target; 0: build
# and replay the corpus only). Without targets: every one (tests/fuzz/fuzz_*).
# Environment: IRPOS_JOBS (default: nproc) for the build and the number of fuzzers at a time;
# IRPOS_CCACHE=0 without ccache.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
shift || true
root=$PWD
build=$root/build-asan
jobs=${IRPOS_JOBS:-$(nproc)}

scripts/configure-clang.sh asan
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  mapfile -t targets < <(cd tests/fuzz && ls fuzz_*.c fuzz_*.cpp | sed 's/\.c\(pp\)\{0,1\}$//')
fi
start=$SECONDS
cmake --build "$build" -j "$jobs" --target "${targets[@]}"
echo "fuzz: build $((SECONDS - start)) s"
start=$SECONDS

# Reports from the libraries we link but do not instrument are still reports: nothing suppressed.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# One target: its committed inputs once (the regression inputs must pass), then fuzzing. Writes
# its verdict (ok, corpus or found) to findings/<target>/verdict; runs beside the others.
fuzz_one() {  # target
  local t=$1 corpus=$root/tests/fuzz/corpus/$1 work=$build/corpus/$1 findings=$build/findings/$1
  local dict=()
  mkdir -p "$work" "$findings"
  if [ -f "$root/tests/fuzz/$t.dict" ]; then dict=(-dict="$root/tests/fuzz/$t.dict"); fi
  if ! "$build/fuzz/$t" -runs=0 "$corpus" >"$findings/regress.log" 2>&1; then
    echo corpus >"$findings/verdict"
    return
  fi
  # libFuzzer takes -max_total_time=0 as "no limit": 0 s means build and replay only.
  if [ "$seconds" != 0 ] && ! "$build/fuzz/$t" -max_total_time="$seconds" -timeout=10 \
      -rss_limit_mb=2048 -max_len=65536 -artifact_prefix="$findings/" -print_final_stats=1 \
      "${dict[@]}" "$work" "$corpus" >"$findings/run.log" 2>&1; then
    echo found >"$findings/verdict"
    return
  fi
  echo ok >"$findings/verdict"
}

# A fuzzer is one process on one core: $jobs of them at a time (2 on CI's 2 cores halve the
# wall time of the run; the figures are per target either way).
echo "fuzz: ${#targets[@]} targets, ${seconds} s each, $jobs at a time"
for t in "${targets[@]}"; do
  rm -f "$build/findings/$t/verdict"
  fuzz_one "$t" &
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
done
wait
failed=()
for t in "${targets[@]}"; do
  findings=$build/findings/$t
  case $(cat "$findings/verdict" 2>/dev/null || echo missing) in
    ok)
      if [ "$seconds" != 0 ]; then
        grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb|cov: " "$findings/run.log" |
          tail -3 | sed "s/^/fuzz: $t: /"
      fi
      ;;
    corpus)
      echo "fuzz: $t FAILED on its committed corpus:" >&2
      tail -40 "$findings/regress.log" >&2
      failed+=("$t")
      ;;
    *)
      echo "fuzz: $t FOUND a problem (input in $findings/):" >&2
      grep -E "ERROR|SUMMARY|==[0-9]+==|Test unit written" "$findings/run.log" | head -20 >&2
      failed+=("$t")
      ;;
  esac
done

if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: problems in ${failed[*]}" >&2
  exit 1
fi
echo "fuzz: ${#targets[@]} targets ran ${seconds} s each, no findings ($((SECONDS - start)) s)"
