#!/usr/bin/env bash
# Sanitizer runs (scripts/test.sh runs both with IRPOS_SANITIZE=1). Each has a build folder of its own and builds
# only what its tests need. Usage: scripts/sanitize.sh [asan|tsan]... (default both)
#   asan  build-asan/: ASan + UBSan (GCC), every unit and integration test (ctest -L
#         'unit|integration'; the system tests are not built).
#   tsan  build-tsan/: TSan over the threaded parts' unit tests: the latest-frame slot
#         (FrameSlot), the service's threads and the recorder (Service, FanoutSink,
#         RecorderSink), the CAN bridge (Bridge), the dashboard's frame hub and sessions
#         (DashboardServer, DashboardLimits).
# Suppressions: tests/sanitizers/*.supp, each entry with its reason (none hides our own code).
set -euo pipefail
cd "$(dirname "$0")/.."
# ccache when it is installed, unless IRPOS_CCACHE=0 (a CI that keeps its folder rebuilds fast).
launcher=()
if [ "${IRPOS_CCACHE:-1}" != 0 ] && command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
root=$PWD
jobs=$(nproc)
runs=("$@")
if [ ${#runs[@]} -eq 0 ]; then runs=(asan tsan); fi

configure() {  # build-dir sanitizers
  cmake -S . -B "$1" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DIRPOS_WERROR=ON "${launcher[@]}" \
    -DIRPOS_SANITIZE="$2" -DIRPOS_BUILD_BENCH=OFF -DIRPOS_BUILD_SYSTEM_TESTS=OFF \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" >/dev/null
}

for run in "${runs[@]}"; do
  case $run in
    asan)
      configure build-asan address,undefined
      cmake --build build-asan -j "$jobs"
      export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
      export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
      export LSAN_OPTIONS=suppressions=$root/tests/sanitizers/lsan.supp
      (cd build-asan && ctest --output-on-failure -j "$jobs" -L 'unit|integration')
      ;;
    tsan)
      configure build-tsan thread
      cmake --build build-tsan -j "$jobs" --target irpos_app_tests irpos_runtime_tests \
        irpos_can_bridge_tests irpos_dashboard_tests
      export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$root/tests/sanitizers/tsan.supp"
      (cd build-tsan && ctest --output-on-failure -j "$jobs" \
        -R '^(FrameSlot|Service|FanoutSink|RecorderSink|Bridge|DashboardServer|DashboardLimits)\.')
      ;;
    *) echo "sanitize: unknown run '$run' (asan, tsan)" >&2; exit 2 ;;
  esac
done
