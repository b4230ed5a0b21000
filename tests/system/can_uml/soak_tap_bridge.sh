#!/usr/bin/env bash
# The user-mode-linux half of soak_tap.sh (run by run.sh, so inside UML with vcan0 and the TAP
# link up): candump recording vcan0 and irpos-can-bridge on vcan0, its DDS over the TAP link
# only (tap-profiles.xml), until the host side creates the file `stop` in the current folder.
# Writes ready (the bridge is running), candump.log, bridge.log, and bridge.csv (the bridge's
# RSS, descriptors and threads every 10 s), snmp.txt (UML's /proc/net/snmp at the end: UDP
# datagrams its sockets had no room for, RcvbufErrors, are fixes lost before the bridge; its fixes sent are in the host's soak.csv, from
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
# The sampler and the wait for `stop` use bash builtins only: a fork and exec costs the one
# emulated CPU more than a second's worth of fixes (a first version sampling with awk, ls and
# sleep took ~20 s per 10 s round). `pause` is a sleep without a process: a read with a timeout
# on a FIFO nobody writes.
mkfifo /dev/shm/idle && exec 9<> /dev/shm/idle || { echo "no FIFO in /dev/shm"; exit 1; }
pause() { read -r -t "$1" -u 9 _; }
sample() {
  local key val rest rss=0 thr=
  while read -r key val rest; do
    case $key in VmRSS:) rss=$val ;; Threads:) thr=$val ;; esac
  done < "/proc/$bridge_pid/status"
  local fds=("/proc/$bridge_pid/fd/"*)
  printf '%s,%s.%s,%s,%s\n' "$SECONDS" "$((rss / 1024))" "$((rss % 1024 * 10 / 1024))" \
    "${#fds[@]}" "$thr" >> "$out/bridge.csv"
}
echo "t_s,rss_mb,fds,threads" > "$out/bridge.csv"
touch "$out/ready"
SECONDS=0
next=0
until [ -e "$out/stop" ]; do
  kill -0 "$bridge_pid" 2> /dev/null || break
  if [ "$SECONDS" -ge "$next" ]; then
    sample
    next=$((next + 10))
  fi
  pause 1
done
cp /proc/net/snmp "$out/snmp.txt"
kill -TERM "$bridge_pid"
wait "$bridge_pid"
bridge_rc=$?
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
