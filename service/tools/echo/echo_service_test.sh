#!/bin/sh
# irpos-dds-echo against a real irpos-service over UDPv4 on loopback: it must print --count fix
# lines (JSON with a sequence number) and exit 0. A DDS domain of this test alone (from the pid).
# Usage: echo_service_test.sh SERVICE ECHO LOOPBACK_XML
set -eu
service=$1 echo_tool=$2 xml=$3
domain=$(( $$ % 200 + 1 ))
# No dashboard: it is not under test, and its default port 8080 may be taken.
"$service" --source sim:roll --domain-id "$domain" --xml-profiles "$xml" --no-dashboard \
  --log-level warn &
pid=$!
trap 'kill "$pid" 2>/dev/null || true' EXIT
# The reader on the same loopback profile: a reader on every interface announces only the LAN
# address, which the service (on lo only) cannot send to.
out=$("$echo_tool" --domain-id "$domain" --xml-profiles "$xml" --count 5 --timeout 20)
echo "$out"
test "$(echo "$out" | grep -c '"sequence":')" -eq 5
