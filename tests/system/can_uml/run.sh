#!/usr/bin/env bash
# Boots a real Linux kernel as a process (Debian's user-mode-linux) with the host's files as its
# root, and runs `command...` inside it with SocketCAN on vcan0 (init.sh). Exit 0 only when the
# command exited 0 inside: init.sh writes its exit code to OUT_DIR/result, checked here.
# A missing linux.uml fails (scripts/install-deps.sh installs it); never skipped.
#   run.sh OUT_DIR command...          (IRPOS_UML_TIMEOUT: seconds, default 300)
# IRPOS_UML_ARGS: more kernel arguments, split at spaces (none by default), e.g. a network
# device and init.sh's irpos_net (soak_tap.sh: "vec0:transport=tap,ifname=tap0
# irpos_net=vec0,10.213.0.2/24").
set -uo pipefail
out=$1
shift
here=$(cd "$(dirname "$0")" && pwd)
uml=$(command -v linux.uml) || {
  echo "FAIL: linux.uml not found: install user-mode-linux (scripts/install-deps.sh)"
  exit 1
}
if ! ls -d /usr/lib/uml/modules/*/kernel/drivers/net/can/vcan.ko > /dev/null 2>&1; then
  echo "FAIL: no vcan module under /usr/lib/uml/modules (user-mode-linux package incomplete)"
  exit 1
fi
command -v insmod > /dev/null && command -v candump > /dev/null || {
  echo "FAIL: insmod (kmod) or candump (can-utils) missing: scripts/install-deps.sh"
  exit 1
}
rm -rf "$out"
mkdir -p "$out"
out=$(cd "$out" && pwd)
printf 'irpos_cmd=%q\n' "$(printf '%q ' "$@")" > "$out/env.sh"

timeout --kill-after=10 "${IRPOS_UML_TIMEOUT:-300}" "$uml" mem=1024M root=/dev/root \
  rootfstype=hostfs rootflags=/ rw "init=$here/init.sh" "irpos_dir=$out" con=null \
  con0=fd:0,fd:1 ${IRPOS_UML_ARGS:-} < /dev/null > "$out/uml.log" 2>&1
uml_rc=$?
[ -f "$out/driver.log" ] && cat "$out/driver.log"
if [ "$uml_rc" -eq 124 ] || [ "$uml_rc" -eq 137 ]; then
  echo "FAIL: linux.uml did not finish within ${IRPOS_UML_TIMEOUT:-300} s"
  tail -20 "$out/uml.log"
  exit 1
fi
if [ ! -f "$out/result" ]; then
  echo "FAIL: no result file from inside UML (linux.uml exit $uml_rc); kernel log:"
  tail -30 "$out/uml.log"
  exit 1
fi
result=$(cat "$out/result")
echo "inside UML: $result"
[ "$result" = "rc=0" ]
