#!/usr/bin/env bash
# The dashboard soak with the CAN bridge, the service on the host: irpos-service with
# soak.mjs's 16 churning viewers and slow WebSocket reader run on the host, only candump and
# irpos-can-bridge run inside user-mode-linux (soak_tap_bridge.sh, through run.sh), and DDS goes
# between them over a TAP device. So the emulated CPU carries the bridge only, not the service,
# Node and the bridge at once (soak.sh: ~8 fps on a loaded host).
# The network is private: a network namespace made for this run (irpos-soak-PID) with its own
# lo and tap0 (10.213.0.1/24); UML runs in it with `vec0:transport=tap,ifname=tap0`, its vec0
# is 10.213.0.2/24 (init.sh's irpos_net); the service, soak.mjs and UML all run in the
# namespace, DDS whitelists the TAP addresses only (tap-profiles.xml). The namespace (and tap0
# with it) is deleted on exit, failure or signal included. Needs root (ip netns, /dev/net/tun).
#   tests/system/can_uml/soak_tap.sh BUILD_DIR OUT_DIR [soak.mjs options: --duration-s ...]
# IRPOS_UML_NICE: nice increment of the UML side only (default 0; e.g. -5 on a shared host, so
# the emulated CPU of the bridge is not starved by others' builds).
# Output in OUT_DIR: soak.json, soak.csv, soak.log, service.log (the service, soak.mjs), load.csv
# (the host's load average every 60 s), uml/ (bridge.log, bridge.csv, candump.log, uml.log) and
# can_status.csv (the bridge's irpos/can_status read off tap0 by can_status_capture.py: its
# counters once a second, and the UDP packets each way, as the wire saw them) and
# can_soak.json: exit 0 only if soak.mjs --check passed, the bridge stopped cleanly, and the
# service's published fixes, the bridge's received and sent fixes and each of the position,
# orientation, quality and LED-set frames on vcan0 are one number, candump losing none, and the
# bridge's RSS, descriptors and threads after the first 60 s stay within 4 MB, 2 and 1 of the
# first 60 s's peaks (IRPOS_BRIDGE_MAX_{RSS_MB,FDS,THREADS}_GROWTH): its sockets and threads are
# made at the start (a CAN reopen replaces its socket), its DDS history is preallocated.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=soak_counts.sh
. "$here/soak_counts.sh"
root=$(cd "$here/../../.." && pwd)
[ $# -ge 2 ] || { echo "usage: $0 BUILD_DIR OUT_DIR [soak.mjs options]"; exit 2; }
build=$(cd "$1" && pwd) || exit 2
mkdir -p "$2" && out=$(cd "$2" && pwd) || exit 2
shift 2
[ "$(id -u)" = 0 ] || { echo "FAIL: needs root (ip netns, tap device)"; exit 1; }
command -v python3 > /dev/null || { echo "FAIL: python3 missing (can_status_capture.py)"; exit 1; }
xml=$here/tap-profiles.xml
domain=7  # the namespace has no other DDS participant than these two
duration=3600
args=("$@")
for ((i = 0; i < ${#args[@]}; ++i)); do
  [ "${args[$i]}" = --duration-s ] && duration=${args[$((i + 1))]}
done
ns=irpos-soak-$$
uml_pid=
load_pid=
capture_pid=
cleanup() {
  [ -n "$load_pid" ] && kill "$load_pid" 2> /dev/null
  [ -n "$capture_pid" ] && kill "$capture_pid" 2> /dev/null
  # run.sh's linux.uml gets the stop file first; SIGTERM only if it is still up after that.
  if [ -n "$uml_pid" ] && kill -0 "$uml_pid" 2> /dev/null; then
    touch "$out/uml/stop"
    for _ in $(seq 30); do kill -0 "$uml_pid" 2> /dev/null || break; sleep 1; done
    kill -TERM -- "-$uml_pid" 2> /dev/null
    wait "$uml_pid" 2> /dev/null
  fi
  ip netns pids "$ns" 2> /dev/null | xargs -r kill -KILL 2> /dev/null
  ip netns del "$ns" 2> /dev/null
}
trap cleanup EXIT
trap 'exit 130' INT TERM
in_ns() { ip netns exec "$ns" "$@"; }
ip netns add "$ns" || { echo "FAIL: ip netns add $ns"; exit 1; }
ip -n "$ns" link set lo up &&
  in_ns ip tuntap add dev tap0 mode tap &&
  ip -n "$ns" addr add 10.213.0.1/24 dev tap0 &&
  ip -n "$ns" link set tap0 up || { echo "FAIL: tap0 in $ns"; exit 1; }

(
  echo "t_s,load1,load5,load15"
  start=$(date +%s)
  while :; do
    read -r l1 l5 l15 _ < /proc/loadavg
    echo "$(($(date +%s) - start)),$l1,$l5,$l15"
    sleep 60
  done
) > "$out/load.csv" &
load_pid=$!

in_ns python3 "$here/can_status_capture.py" "$out/can_status.csv" 2> "$out/capture.err" &
capture_pid=$!

rm -rf "$out/uml"  # no ready/stop file from an earlier run
# UML's own timeout: the soak, the service's start and the wind-down, with room.
set -m  # its own process group, so cleanup can stop run.sh and linux.uml together
IRPOS_UML_TIMEOUT=$((duration + 600)) \
  IRPOS_UML_ARGS="vec0:transport=tap,ifname=tap0 irpos_net=vec0,10.213.0.2/24" \
  nice -n "${IRPOS_UML_NICE:-0}" ip netns exec "$ns" \
  "$here/run.sh" "$out/uml" "$here/soak_tap_bridge.sh" "$build" "$domain" > "$out/run.log" 2>&1 &
uml_pid=$!
set +m
for _ in $(seq 120); do
  [ -e "$out/uml/ready" ] && break
  kill -0 "$uml_pid" 2> /dev/null || break
  sleep 1
done
if [ ! -e "$out/uml/ready" ]; then
  echo "FAIL: the bridge in UML did not start"
  cat "$out/run.log"
  tail -20 "$out/uml/uml.log" 2> /dev/null
  exit 1
fi
in_ns node "$root/dashboard/bench/soak.mjs" --service "$build/bin/irpos-service" \
  --xml-profiles "$xml" --domain-id "$domain" --csv "$out/soak.csv" \
  --service-log "$out/service.log" --check "$@" > "$out/soak.json" 2> "$out/soak.log"
soak_rc=$?
problems=()
[ "$soak_rc" = 0 ] || problems+=("soak.mjs --check exited $soak_rc (soak.json: problems)")

# The service is stopped; the bridge has nothing in flight after a second.
sleep 1
touch "$out/uml/stop"
wait "$uml_pid"
uml_rc=$?
uml_pid=
cat "$out/run.log"
[ "$uml_rc" = 0 ] || problems+=("the UML side failed (run.log): exit $uml_rc")

soak_fix_counts "$out/soak.json" "$out/uml/bridge.log" "$out/uml/candump.log"
# UDP datagrams UML's sockets dropped (no room in the receive buffer, or bad): the fixes (and
# discovery traffic) that never reached the bridge's reader.
udp=$(awk '$1 == "Udp:" { if (!h) { for (i = 2; i <= NF; ++i) col[$i] = i; h = 1 }
  else print $col["InErrors"], $col["RcvbufErrors"] }' "$out/uml/snmp.txt" 2> /dev/null)
read -r udp_in_errors udp_rcvbuf_errors <<< "$udp"
# The bridge's growth after the warm-up: max after 60 s minus max within the first 60 s.
growth=$(awk -F, 'NR > 1 { for (i = 2; i <= 4; ++i) if ($1 <= 60) { if ($i > w[i]) w[i] = $i }
  else { later = 1; if ($i > l[i]) l[i] = $i } }
  END { if (later) printf "%.1f %d %d", l[2] - w[2], l[3] - w[3], l[4] - w[4] }' "$out/uml/bridge.csv")
read -r rss_growth fd_growth thread_growth <<< "$growth"
if [ -z "$growth" ]; then
  problems+=("no bridge samples after the warm-up (uml/bridge.csv)")
else
  awk -v g="$rss_growth" -v m="${IRPOS_BRIDGE_MAX_RSS_MB_GROWTH:-4}" 'BEGIN { exit !(g <= m) }' ||
    problems+=("the bridge's RSS grew $rss_growth MB")
  [ "$fd_growth" -le "${IRPOS_BRIDGE_MAX_FDS_GROWTH:-2}" ] ||
    problems+=("the bridge's descriptors grew by $fd_growth")
  [ "$thread_growth" -le "${IRPOS_BRIDGE_MAX_THREADS_GROWTH:-1}" ] ||
    problems+=("the bridge's threads grew by $thread_growth")
fi
{
  soak_fix_counts_json
  printf ' "uml_udp_in_errors": %s, "uml_udp_rcvbuf_errors": %s,\n' "${udp_in_errors:-null}" \
    "${udp_rcvbuf_errors:-null}"
  printf ' "bridge_growth_after_warmup": {"rss_mb": %s, "fds": %s, "threads": %s},\n' \
    "${rss_growth:-null}" "${fd_growth:-null}" "${thread_growth:-null}"
  soak_problems_json
} > "$out/can_soak.json"
cat "$out/can_soak.json"
[ ${#problems[@]} -eq 0 ]
