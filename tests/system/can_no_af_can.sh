#!/usr/bin/env bash
# irpos-can-bridge on a kernel without AF_CAN (like this CI host's) must stop at once with exit
# code 3 and say what is missing, not retry forever. On a kernel with SocketCAN loaded there is
# nothing to check here (exit 77: skipped; the UML test covers the working path).
#   can_no_af_can.sh BRIDGE_EXE
set -uo pipefail
if [ -e /proc/net/can ] || grep -qw can /proc/modules 2>/dev/null; then
  echo "this kernel has AF_CAN: nothing to check"
  exit 77
fi
out=$(timeout 20 "$1" --interface vcan0 2>&1)
rc=$?
echo "$out"
echo "exit code $rc"
[ "$rc" -eq 3 ] && grep -q "no AF_CAN" <<< "$out"
