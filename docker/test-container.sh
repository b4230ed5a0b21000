#!/usr/bin/env bash
# End-to-end check of the container deployment with podman (no Docker engine needed), as root:
#   1. the local base images debian:bookworm(-slim), debootstrapped from the host's Debian mirror
#      (cached: docker/podman/make-base-image.sh)
#   2. docker/Dockerfile builds (the whole project is compiled: ~20 min on 2 cores; timed)
#   3. the runtime image: non-root user, every binary starts (--help)
#   4. irpos-service in the image with host networking: its dashboard answers on the host's
#      127.0.0.1 (/api/status), and irpos-dds-echo on the host receives rt/irpos/fix from it
#      (DDS over UDPv4 on loopback, a domain of this run alone); SIGTERM stops it with exit 0
#   5. docker/compose.yaml through docker-compose against `podman system service`: `config`
#      validates, `up` starts the service (its own domain and dashboard port) and the compose
#      health check (curl in the container) reports healthy, `down` removes it
# Not in ctest (too slow for CI: README "Containers"). Needs podman, runc, debootstrap,
# docker-compose, curl (DEVELOPERS.md "Containers (podman)") and irpos-dds-echo built on the
# host (scripts/build.sh; or IRPOS_BUILD_DIR=<dir> of a configured build tree).
# Usage: docker/test-container.sh            exit 0 when every check passed
# Env: IRPOS_BUILD_DIR (default build), IRPOS_TEST_IMAGE (default localhost/irpos:test),
#      CONTAINERS_CONF (default docker/podman/containers.conf)
set -euo pipefail

repo=$(cd "$(dirname "$0")/.." && pwd)
export CONTAINERS_CONF=${CONTAINERS_CONF:-$repo/docker/podman/containers.conf}
image=${IRPOS_TEST_IMAGE:-localhost/irpos:test}
build_dir=${IRPOS_BUILD_DIR:-$repo/build}
run_id=irpos-test-$$
work=$(mktemp -d "/tmp/$run_id.XXXXXX")
container=""
api_pid=""
compose_up=false

log() { echo "test-container: $*"; }
fail() {
  echo "test-container: FAIL: $*" >&2
  exit 1
}

cleanup() {
  local rc=$?
  if [ -n "$container" ]; then
    if [ "$rc" -ne 0 ]; then
      echo "--- logs of $container" >&2
      podman logs --tail 40 "$container" >&2 || true
    fi
    podman rm -f -t 2 "$container" >/dev/null 2>&1 || true
  fi
  if $compose_up; then
    compose down -t 5 >/dev/null 2>&1 || true
  fi
  if [ -n "$api_pid" ]; then
    kill "$api_pid" 2>/dev/null || true
    wait "$api_pid" 2>/dev/null || true
  fi
  rm -rf "$work"
  if [ "$rc" -eq 0 ]; then log "PASS"; else echo "test-container: exit code $rc" >&2; fi
}
trap cleanup EXIT

# --- prerequisites ------------------------------------------------------------------------
[ "$(id -u)" -eq 0 ] || fail "run as root (debootstrap, rootful podman)"
for tool in podman runc debootstrap docker-compose curl python3; do
  command -v "$tool" >/dev/null || fail "$tool missing (DEVELOPERS.md: Containers (podman))"
done
echo_tool=$build_dir/bin/irpos-dds-echo
if [ ! -x "$echo_tool" ]; then
  [ -f "$build_dir/build.ninja" ] || fail "$echo_tool missing: run scripts/build.sh first"
  log "building irpos-dds-echo in $build_dir"
  cmake --build "$build_dir" --target irpos-dds-echo >/dev/null
fi

# A free TCP port on 127.0.0.1 (the kernel's choice), and a DDS domain of this run (1..200).
free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}
domain=$(($$ % 200 + 1))

# Polls `$@` every 0.5 s for at most $timeout seconds; true as soon as it succeeds.
wait_for() {
  local timeout=$1
  shift
  local deadline=$((SECONDS + timeout))
  until "$@" >/dev/null 2>&1; do
    [ "$SECONDS" -lt "$deadline" ] || return 1
    sleep 0.5
  done
}

# --- 1. base images -----------------------------------------------------------------------
"$repo/docker/podman/make-base-image.sh"

# --- 2. image build -----------------------------------------------------------------------
log "building $image (docker/Dockerfile)"
start=$SECONDS
podman build --pull=never --network host -f "$repo/docker/Dockerfile" -t "$image" "$repo" \
  >"$work/build.log" 2>&1 || {
  tail -n 40 "$work/build.log" >&2
  fail "podman build"
}
log "image built in $((SECONDS - start)) s"
podman images --format '{{.Repository}}:{{.Tag}} {{.Size}}' "$image" | sed 's/^/test-container: image size: /'

# --- 3. runtime image ---------------------------------------------------------------------
uid=$(podman run --rm --pull=never --entrypoint id "$image" -u)
[ "$uid" != 0 ] || fail "the image runs as root"
log "runs as uid $uid ($(podman run --rm --pull=never --entrypoint id "$image" -un))"
for exe in irpos-service irpos-can-bridge irpos-calibrate irpos-eval irpos-sim irpos-bench \
  irpos-latency-bench irpos-dds-echo irpos-site; do
  podman run --rm --pull=never --entrypoint "$exe" "$image" --help >/dev/null ||
    fail "$exe --help in the image"
done
log "every binary starts in the image"

# --- 4. the service in the image, seen from the host --------------------------------------
port=$(free_port)
container=$run_id
podman run -d --pull=never --name "$container" --network host "$image" \
  --source sim:figure_eight --domain-id "$domain" \
  --xml-profiles /opt/irpos/share/irpos/dds/loopback.xml \
  --dashboard-address 127.0.0.1 --dashboard-port "$port" >/dev/null
status_url=http://127.0.0.1:$port/api/status
wait_for 30 curl -fsS "$status_url" || fail "dashboard $status_url did not answer within 30 s"
curl -fsS "$status_url" >"$work/status.json"
python3 -c 'import json, sys; json.load(open(sys.argv[1]))' "$work/status.json" ||
  fail "$status_url is not JSON: $(head -c 300 "$work/status.json")"
log "dashboard answers on the host: $status_url -> $(head -c 160 "$work/status.json")"

# The host side reads like the system tests' reader: UDPv4, unicast peer 127.0.0.1.
"$echo_tool" --domain-id "$domain" --udp-only --peer 127.0.0.1 --count 30 --timeout 30 \
  >"$work/fixes.jsonl" || fail "fewer than 30 fixes from the container on the host (domain $domain)"
valid=$(grep -c '"status":0' "$work/fixes.jsonl" || true)
[ "$valid" -gt 0 ] || fail "30 fixes on the host, none valid: $(head -n 1 "$work/fixes.jsonl")"
log "host DDS reader got 30 rt/irpos/fix samples from the container, $valid valid (domain $domain)"

podman stop -t 10 "$container" >/dev/null
exit_code=$(podman inspect --format '{{.State.ExitCode}}' "$container")
[ "$exit_code" = 0 ] || fail "irpos-service exited with $exit_code after SIGTERM"
log "SIGTERM: irpos-service exited 0"
podman rm "$container" >/dev/null
container=""

# --- 5. compose against podman's Docker API -----------------------------------------------
sock=$work/podman.sock
podman system service --time=0 "unix://$sock" >"$work/podman-service.log" 2>&1 &
api_pid=$!
wait_for 10 test -S "$sock" || fail "podman system service did not open $sock"
export DOCKER_HOST=unix://$sock
# The real docker/config, on a domain of this run (so nothing else on domain 0 sees the fixes).
mkdir -p "$work/config"
cp -r "$repo/docker/config/." "$work/config/"
sed -i "s/^  domain_id: 0/  domain_id: $domain/" "$work/config/irpos.yaml"
grep -q "domain_id: $domain" "$work/config/irpos.yaml" || fail "cannot set the domain in irpos.yaml"
compose_port=$(free_port)
export IRPOS_IMAGE=$image IRPOS_CONFIG_DIR=$work/config IRPOS_DASHBOARD_PORT=$compose_port
compose() { docker-compose -p "$run_id" -f "$repo/docker/compose.yaml" "$@"; }

compose config -q || fail "docker-compose config"
log "compose.yaml valid"
compose_up=true
compose up -d --no-build irpos-service >"$work/compose-up.log" 2>&1 || {
  cat "$work/compose-up.log" >&2
  fail "docker-compose up"
}
cid=$(compose ps -q irpos-service)
[ -n "$cid" ] || fail "docker-compose up started no irpos-service container"
# podman runs the health check on request (no systemd timers here): the compose file's test.
wait_for 30 podman healthcheck run "$cid" || {
  podman logs --tail 40 "$cid" >&2 || true
  fail "compose health check (dashboard) not healthy within 30 s"
}
curl -fsS "http://127.0.0.1:$IRPOS_DASHBOARD_PORT/api/status" >/dev/null ||
  fail "compose service's dashboard does not answer on the host"
log "compose: irpos-service healthy, dashboard on 127.0.0.1:$IRPOS_DASHBOARD_PORT"
compose down -t 10 >/dev/null 2>&1 || fail "docker-compose down"
compose_up=false
[ -z "$(compose ps -q)" ] || fail "containers left after docker-compose down"
log "compose: down"
