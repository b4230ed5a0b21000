#!/usr/bin/env bash
# Sanitizer runs (scripts/test.sh runs both unless IRPOS_SANITIZE=0). Debian's clang 14, a build
# folder each, and only the test executables each run needs (not the tree: DEVELOPERS.md has what that costs and buys).
# Usage: scripts/sanitize.sh [asan|tsan]... (default both)
#   asan  build-asan/: ASan + UBSan over every GoogleTest case of every unit-test executable
#         (the dashboard's too) and of the integration tests (irpos_integration_tests, the DDS
#         loopback and Cyclone interop tests): everything ctest labels unit or integration except
#         the command-line tests of executables, and nothing of tests/system (several processes,
#         browsers, UML).
#   tsan  build-tsan/: TSan over the threaded parts' tests: the latest-frame slot (FrameSlot),
#         the service's threads and the recorders (Service, FanoutSink, RecorderSink,
#         McapRecording), the CAN
#         bridge (Bridge), the IMU feed (AttitudeFeed), a camera's reopening
#         (ReconnectingSource) and its reader thread (LiveCapture), the dashboard's frame hub
#         (FrameHub, its own small library); with IRPOS_SANITIZE_DASHBOARD=1 also the dashboard's
#         sessions over HTTP, WebSocket and TLS (DashboardServer, DashboardLimits,
#         DashboardHostile, DashboardHosts, DashboardTls, DashboardFdLimit, DashboardFoxglove).
# Environment: IRPOS_JOBS (default: nproc) for the build and ctest; IRPOS_CCACHE=0 without ccache;
# IRPOS_SANITIZE_DASHBOARD=1 adds the dashboard to the tsan run (below).
# Suppressions: tests/sanitizers/*.supp, each entry with its reason (none hides our own code;
# ubsan_fd_limit.supp is one test's, set by dashboard/CMakeLists.txt).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
jobs=${IRPOS_JOBS:-$(nproc)}
runs=("$@")
if [ ${#runs[@]} -eq 0 ]; then runs=(asan tsan); fi

asan_targets=(irpos_common_tests irpos_yaml_tests irpos_vision_tests irpos_body_tests
  irpos_sim_tests irpos_replay_tests irpos_calib_tests irpos_tool_progress_tests irpos_app_tests
  irpos_channels_tests irpos_runtime_tests irpos_dds_unit_tests irpos_dds_security_unit_tests
  irpos_can_frames_tests irpos_can_bridge_tests irpos_mavlink_tests irpos_mavlink_config_tests
  irpos_mcap_tests irpos_integration_tests irpos_dds_loopback_tests irpos_dds_interop_tests
  irpos_dashboard_tests irpos_frame_hub_tests)
tsan_targets=(irpos_app_tests irpos_runtime_tests irpos_can_bridge_tests irpos_frame_hub_tests)
# The suites of those executables that run threads of ours (the rest are pure functions, which
# the asan run covers).
tsan_tests='FrameSlot|Service|FanoutSink|RecorderSink|McapRecording|AttitudeFeed|ReconnectingSource'
tsan_tests+='|LiveCapture'
tsan_tests+='|Bridge'
tsan_tests+='|FrameHub'
# The dashboard's TSan suites only with IRPOS_SANITIZE_DASHBOARD=1: the TSan build of its
# library is another ~10 min of CPU (its ASan build is shared with the fuzz targets; DEVELOPERS.md).
exclude='_NOT_BUILT$'
if [ "${IRPOS_SANITIZE_DASHBOARD:-0}" != 0 ]; then
  tsan_targets+=(irpos_dashboard_tests)
  tsan_tests+='|DashboardServer|DashboardLimits|DashboardHostile|DashboardHosts|DashboardTls'
  tsan_tests+='|DashboardFdLimit|DashboardFoxglove'
fi
tsan_tests="^($tsan_tests)\\."

# Runs a step and prints its wall and CPU time (user + system, children included): CPU time is
# what predicts the time on an idle machine when this one is shared (DEVELOPERS.md).
timed() {  # label command...
  local label=$1 rc=0 t
  shift
  t=$(mktemp)
  /usr/bin/time -o "$t" -f "%e %U %S" "$@" || rc=$?
  # The last line: time(1) puts "Command exited with non-zero status N" before it on a failure.
  read -r wall user sys < <(tail -n 1 "$t") || true
  rm -f "$t"
  echo "sanitize: $label ${wall:-?} s wall, ${user:-?} s user + ${sys:-?} s sys CPU (load $(cut -d' ' -f1-3 /proc/loadavg))"
  return $rc
}

# Only the GoogleTest cases (Suite.Name: -R '\.'; the command-line tests of the executables not
# built are not); an executable not built leaves a "<target>_NOT_BUILT" placeholder: excluded.
for run in "${runs[@]}"; do
  case $run in
    asan)
      scripts/configure-clang.sh asan
      timed "asan build" cmake --build build-asan -j "$jobs" --target "${asan_targets[@]}"
      # new_delete_type_mismatch=0: Fast DDS 2.9.1 (Debian 12) deletes its own statistics
      # members (StatisticsWriterAncillary, 88 bytes) through a unique_ptr of their base
      # (StatisticsAncillary, 56 bytes) in RTPSWriter's destructor, inside libfastrtps, at every
      # DataWriter deletion; ASan cannot suppress this report by function or library. In our
      # code that defect (deleting through a base without a virtual destructor) is a compile
      # error already: -Wnon-virtual-dtor and -Wall's -Wdelete-non-virtual-dtor with -Werror.
      export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:new_delete_type_mismatch=0
      export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
      export LSAN_OPTIONS=suppressions=$root/tests/sanitizers/lsan.supp
      timed "asan tests" ctest --test-dir build-asan --output-on-failure -j "$jobs" \
        -L 'unit|integration' -R '\.' -E "$exclude"
      ;;
    tsan)
      scripts/configure-clang.sh tsan
      timed "tsan build" cmake --build build-tsan -j "$jobs" --target "${tsan_targets[@]}"
      export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$root/tests/sanitizers/tsan.supp"
      timed "tsan tests" ctest --test-dir build-tsan --output-on-failure -j "$jobs" -E "$exclude" \
        -R "$tsan_tests"
      ;;
    *) echo "sanitize: unknown run '$run' (asan, tsan)" >&2; exit 2 ;;
  esac
done
