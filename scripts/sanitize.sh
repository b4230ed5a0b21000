#!/usr/bin/env bash
# Sanitizer runs (scripts/test.sh runs both). Debian's clang 14, a build folder each, and only the
# unit-test executables of the code that parses outside input or runs threads of ours (not the
# whole tree: DEVELOPERS.md has what that costs and buys).
# Usage: scripts/sanitize.sh [asan|tsan]... (default both)
#   asan  build-asan/: ASan + UBSan over every test of the executables in asan_targets: the
#         common helpers (input files, calibration pre-scan), the vision core, the service's
#         config, sources and frame slot, the runtime (service threads, recorder, DDS sink), the
#         recordings' readers, the CAN frames and the dashboard server.
#   tsan  build-tsan/: TSan over the threaded parts' tests: the latest-frame slot (FrameSlot),
#         the service's threads and the recorder (Service, FanoutSink, RecorderSink), the CAN
#         bridge (Bridge), the dashboard's frame hub and sessions (DashboardServer,
#         DashboardLimits).
# Environment: IRPOS_JOBS (default: nproc) for the build and ctest; IRPOS_CCACHE=0 without ccache.
# Suppressions: tests/sanitizers/*.supp, each entry with its reason (none hides our own code).
set -euo pipefail
cd "$(dirname "$0")/.."
# ccache when it is installed, unless IRPOS_CCACHE=0 (a CI that keeps its folder rebuilds fast).
launcher=()
if [ "${IRPOS_CCACHE:-1}" != 0 ] && command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
root=$PWD
jobs=${IRPOS_JOBS:-$(nproc)}
runs=("$@")
if [ ${#runs[@]} -eq 0 ]; then runs=(asan tsan); fi

asan_targets=(irpos_common_tests irpos_vision_tests irpos_app_tests irpos_runtime_tests
  irpos_replay_tests irpos_can_frames_tests irpos_dashboard_tests)
tsan_targets=(irpos_app_tests irpos_runtime_tests irpos_can_bridge_tests irpos_dashboard_tests)

# Warnings as errors stay with the GCC build (scripts/build.sh): clang 14 warns where GCC does
# not (NAN, a float, promoted to double in the vision tests), and warnings are not what these
# runs look for; they are printed.
configure() {  # build-dir sanitizers
  cmake -S . -B "$1" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DIRPOS_WERROR=OFF "${launcher[@]}" \
    -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
    -DIRPOS_SANITIZE="$2" -DIRPOS_BUILD_BENCH=OFF -DIRPOS_BUILD_SYSTEM_TESTS=OFF \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" \
    >"$1.configure.log" 2>&1 || { cat "$1.configure.log" >&2; exit 1; }
}

# Only the GoogleTest cases (Suite.Name: -R '\.'; the command-line tests of the executables not
# built are not); an executable not built leaves a "<target>_NOT_BUILT" placeholder: excluded.
for run in "${runs[@]}"; do
  case $run in
    asan)
      configure build-asan address,undefined
      start=$SECONDS
      cmake --build build-asan -j "$jobs" --target "${asan_targets[@]}"
      echo "sanitize: asan build $((SECONDS - start)) s"; start=$SECONDS
      export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:fast_unwind_on_malloc=0
      export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
      # tests/sanitizers/lsan.supp says why leaks need whole stacks (fast_unwind_on_malloc=0).
      export LSAN_OPTIONS=suppressions=$root/tests/sanitizers/lsan.supp
      (cd build-asan && ctest --output-on-failure -j "$jobs" -L unit -R '\.' -E '_NOT_BUILT$')
      echo "sanitize: asan tests $((SECONDS - start)) s"
      ;;
    tsan)
      configure build-tsan thread
      start=$SECONDS
      cmake --build build-tsan -j "$jobs" --target "${tsan_targets[@]}"
      echo "sanitize: tsan build $((SECONDS - start)) s"; start=$SECONDS
      export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$root/tests/sanitizers/tsan.supp"
      (cd build-tsan && ctest --output-on-failure -j "$jobs" -E '_NOT_BUILT$' \
        -R '^(FrameSlot|Service|FanoutSink|RecorderSink|Bridge|DashboardServer|DashboardLimits)\.')
      echo "sanitize: tsan tests $((SECONDS - start)) s"
      ;;
    *) echo "sanitize: unknown run '$run' (asan, tsan)" >&2; exit 2 ;;
  esac
done
