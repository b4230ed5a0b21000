#!/usr/bin/env bash
# The user-mode-linux half of soak_tap.sh (run by run.sh, so inside UML with vcan0 and the TAP
# link up): candump recording vcan0 and irpos-can-bridge on vcan0, its DDS over the TAP link
# only (tap-profiles.xml), until the host side creates the file `stop` in the current folder.
# Writes ready (the bridge is running), candump.log, bridge.log, and bridge.csv (the bridge's
# RSS, descriptors and threads every 10 s; its fixes sent are in the host's soak.csv, from
# irpos/can_status). candump writes to UML's tmpfs and its log is copied at the end: a write to
# the host's file system per frame (300 a second) would cost the one emulated CPU more than the
# bridge itself.
#   soak_tap_bridge.sh BUILD_DIR DOMAIN_ID
# Exit 0 only if the bridge stopped cleanly (exit code 0) on SIGTERM.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=$1
domain=$2
out=$PWD
# -d: frames candump itself lost are reported (DROPCOUNT lines), so a count below the bridge's
# is not blamed on the bridge; -r: a receive buffer that loses none under load.
dump=/dev/shm/candump.log
# Block-buffered (not stdbuf -oL): one write per 4 KiB, not per frame; SIGTERM flushes it.
candump -L -D -d -r 4194304 vcan0 > "$dump" 2> "$out/candump.err" &
candump_pid=$!
"$build/bin/irpos-can-bridge" --interface vcan0 --domain-id "$domain" \
  --xml-profiles "$here/tap-profiles.xml" > "$out/bridge.log" 2>&1 &
bridge_pid=$!
sleep 1
kill -0 "$bridge_pid" || { echo "irpos-can-bridge did not start"; cat "$out/bridge.log"; exit 1; }
(
  echo "t_s,rss_mb,fds,threads"
  start=$(date +%s)
  while kill -0 "$bridge_pid" 2> /dev/null; do
    rss=$(awk '/^VmRSS:/ { printf "%.1f", $2 / 1024 }' "/proc/$bridge_pid/status" 2> /dev/null)
    thr=$(awk '/^Threads:/ { print $2 }' "/proc/$bridge_pid/status" 2> /dev/null)
    fds=$(ls "/proc/$bridge_pid/fd" 2> /dev/null | wc -l)
    echo "$(($(date +%s) - start)),$rss,$fds,$thr"
    sleep 10
  done
) > "$out/bridge.csv" &
sampler_pid=$!
touch "$out/ready"
until [ -e "$out/stop" ]; do
  kill -0 "$bridge_pid" 2> /dev/null || break
  sleep 1
done
kill -TERM "$bridge_pid"
wait "$bridge_pid"
bridge_rc=$?
wait "$sampler_pid"
# candump may lag: stop it once its log stops growing.
size=-1
while [ "$(stat -c %s "$dump")" != "$size" ]; do
  size=$(stat -c %s "$dump")
  sleep 2
done
kill -TERM "$candump_pid"
wait "$candump_pid"
cp "$dump" "$out/candump.log"
echo "irpos-can-bridge exited $bridge_rc"
[ "$bridge_rc" = 0 ]
