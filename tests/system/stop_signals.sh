#!/bin/sh
# Signals (issue #17, finding 11). irpos-service: stdout a pipe whose reader went away must not
# kill it (SIGPIPE is ignored; it goes on publishing fixes, read here with irpos-dds-echo), and
# SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2 and SIGTERM each stop it cleanly: exit 0 and its "stopped:"
# line. irpos-can-bridge on this kernel without AF_CAN: its one error line into a closed pipe
# must still end with exit 3, not death by SIGPIPE. DDS on loopback, a domain of this test.
#   stop_signals.sh SERVICE ECHO BRIDGE LOOPBACK_XML
set -u
service=$1 echo_tool=$2 bridge=$3 xml=$4
domain=$(( $$ % 200 + 1 ))
work=$(mktemp -d)
pid=
cleanup() { [ -n "$pid" ] && kill -9 "$pid" 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; [ -f "$work/log" ] && cat "$work/log"; exit 1; }
# Called as `run_service ... &`: exec, so $! is the service itself, not a subshell.
run_service() {
  exec "$service" --source sim:roll --domain-id "$domain" --xml-profiles "$xml" --no-dashboard "$@"
}

for sig in HUP QUIT USR1 USR2 TERM; do
  run_service > "$work/log" 2>&1 &
  pid=$!
  sleep 2
  kill -"$sig" "$pid"
  wait "$pid"
  rc=$?
  pid=
  [ "$rc" -eq 0 ] || fail "SIG$sig: exit code $rc, expected 0"
  grep -q "stopping" "$work/log" || fail "SIG$sig: no 'stopping' line"
  grep -q "stopped: " "$work/log" || fail "SIG$sig: no 'stopped:' line"
  echo "SIG$sig: exit 0, $(grep -o 'stopped: .*' "$work/log")"
done

# stdout into a FIFO whose only reader opens and leaves at once.
mkfifo "$work/out"
run_service > "$work/out" 2> "$work/log" &
pid=$!
: < "$work/out"
sleep 2
kill -0 "$pid" 2>/dev/null || { wait "$pid"; fail "killed with its log pipe closed (exit $?)"; }
fixes=$("$echo_tool" --domain-id "$domain" --xml-profiles "$xml" --count 5 --timeout 20 |
        grep -c '"sequence":')
[ "$fixes" -eq 5 ] || fail "$fixes fixes read after the log pipe closed, expected 5"
kill -TERM "$pid"
wait "$pid"
rc=$?
pid=
[ "$rc" -eq 0 ] || fail "stopped with its log pipe closed: exit code $rc, expected 0"
echo "closed log pipe: 5 fixes still published, exit 0 on SIGTERM"

mkfifo "$work/bridge_out"
"$bridge" --interface vcan0 > "$work/bridge_out" 2>&1 &
pid=$!
: < "$work/bridge_out"
wait "$pid"
rc=$?
pid=
if [ -e /proc/net/can ]; then
  echo "this kernel has AF_CAN: the bridge's closed-pipe exit is not checked here"
else
  [ "$rc" -eq 3 ] || fail "irpos-can-bridge with its log pipe closed: exit code $rc, expected 3"
  echo "irpos-can-bridge, closed log pipe, no AF_CAN: exit 3"
fi
