#!/usr/bin/env bash
# The dashboard soak (dashboard/bench/soak.mjs) with the CAN bridge, all inside one
# user-mode-linux kernel (run.sh): irpos-can-bridge on vcan0, candump recording vcan0, and
# soak.mjs's irpos-service with its 16 churning viewers and slow WebSocket reader, on one DDS
# domain over UML's loopback. Every 10 s it also samples the bridge's RSS, descriptors and
# threads and the fixes on vcan0 so far (bridge.csv); at the end it checks that every fix the
# service published reached CAN: the service's published count ("stopped: ... out"), the
# bridge's received and sent counts ("stopped: N fixes received, M sent, D dropped, S skipped")
# and the frames per fix candump saw must all agree (soak_counts.sh; can_soak.json).
# Run on the host (docs/benchmarks.md, "Dashboard soak with the CAN bridge"):
#   IRPOS_UML_TIMEOUT=4000 tests/system/can_uml/run.sh /tmp/can-soak \
#     tests/system/can_uml/soak.sh build --duration-s 3600
# Arguments: BUILD_DIR (its bin/ has irpos-service and irpos-can-bridge), then soak.mjs's own
# options (--duration-s, --stay-s, ...). Output: the current folder (run.sh's OUT).
# Exit 0 only if soak.mjs --check passed, both programs stopped cleanly and the counts agree.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=soak_counts.sh
. "$here/soak_counts.sh"
root=$(cd "$here/../../.." && pwd)
build=$(cd "$1" && pwd)
shift
xml=$root/service/dds/profiles/loopback.xml
domain=7  # UML's loopback is this kernel's own: no other participant can be on it
out=$PWD
problems=()

# -d: frames candump itself lost are reported in its log (DROPCOUNT lines), so a count below
# the bridge's is not blamed on the bridge; -r: a receive buffer that loses none under load.
stdbuf -oL candump -L -D -d -r 4194304 vcan0 > "$out/candump.log" 2> "$out/candump.err" &
candump_pid=$!
"$build/bin/irpos-can-bridge" --interface vcan0 --domain-id "$domain" --xml-profiles "$xml" \
  > "$out/bridge.log" 2>&1 &
bridge_pid=$!
sleep 2

# The bridge's own figures every 10 s (soak.mjs samples the service).
(
  echo "t_s,rss_mb,fds,threads,can_fixes"
  start=$(date +%s)
  while kill -0 "$bridge_pid" 2> /dev/null; do
    rss=$(awk '/^VmRSS:/ { printf "%.1f", $2 / 1024 }' "/proc/$bridge_pid/status" 2> /dev/null)
    thr=$(awk '/^Threads:/ { print $2 }' "/proc/$bridge_pid/status" 2> /dev/null)
    fds=$(ls "/proc/$bridge_pid/fd" 2> /dev/null | wc -l)
    can=$(grep -c ' vcan0 302#' "$out/candump.log")
    echo "$(($(date +%s) - start)),$rss,$fds,$thr,$can"
    sleep 10
  done
) > "$out/bridge.csv" &
sampler_pid=$!

node "$root/dashboard/bench/soak.mjs" --service "$build/bin/irpos-service" --xml-profiles "$xml" \
  --domain-id "$domain" --csv "$out/soak.csv" --service-log "$out/service.log" --check \
  --start-timeout-s 120 "$@" \
  > "$out/soak.json" 2> "$out/soak.log"
soak_rc=$?
[ "$soak_rc" = 0 ] || problems+=("soak.mjs --check exited $soak_rc (soak.json: problems)")

# The service is stopped; the bridge has nothing in flight after a second.
sleep 1
kill -TERM "$bridge_pid"
wait "$bridge_pid"
bridge_rc=$?
[ "$bridge_rc" = 0 ] || problems+=("irpos-can-bridge exited $bridge_rc")
wait "$sampler_pid"
# candump lags under load: stop it once its log stops growing.
size=-1
while [ "$(stat -c %s "$out/candump.log")" != "$size" ]; do
  size=$(stat -c %s "$out/candump.log")
  sleep 2
done
kill -TERM "$candump_pid"
wait "$candump_pid"

soak_fix_counts "$out/soak.json" "$out/bridge.log" "$out/candump.log"

{
  soak_fix_counts_json
  soak_problems_json
} > "$out/can_soak.json"
cat "$out/can_soak.json"
[ ${#problems[@]} -eq 0 ]
