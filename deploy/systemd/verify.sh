#!/bin/sh
# systemd-analyze verify for the irpos units. verify also checks that ExecStart's binary exists:
# copies of the units point it at a stand-in in a scratch folder, so the check works before (and
# without) installing. Exit 77 (ctest: skipped) where systemd-analyze is missing.
#   verify.sh <units folder> <scratch folder>
set -eu
units=$1
work=$2
if ! command -v systemd-analyze >/dev/null 2>&1; then
  echo "systemd-analyze not found (Debian package systemd): cannot verify the units"
  exit 77
fi
rm -rf "$work"
mkdir -p "$work/bin"
printf '#!/bin/sh\nexit 0\n' > "$work/bin/stand-in"
chmod +x "$work/bin/stand-in"
for unit in "$units"/*.service; do
  sed "s|/usr/local/bin/[a-z-]*|$work/bin/stand-in|" "$unit" > "$work/$(basename "$unit")"
done
# Names of other units (irpos-service.service from the bridge) resolve in $work.
out=$(cd "$work" && SYSTEMD_LOG_LEVEL=notice systemd-analyze verify --man=no ./*.service 2>&1) || {
  echo "$out"
  echo "systemd-analyze verify failed"
  exit 1
}
# verify exits 0 on some problems it only warns about: any output is a finding.
if [ -n "$out" ]; then
  echo "$out"
  echo "systemd-analyze verify reported the lines above"
  exit 1
fi
echo "systemd-analyze verify: $(ls "$work"/*.service | wc -l) units clean"
