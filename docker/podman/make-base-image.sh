#!/usr/bin/env bash
# Makes the two local base images docker/Dockerfile starts from, without any container registry:
#   debian:bookworm       a debootstrap (minbase) of Debian 12 from the host's own Debian mirror
#   debian:bookworm-slim  the same tree without docs, man pages and locales, and with dpkg told
#                         not to install them (what Debian's official -slim images do)
# Both carry the host's Debian apt sources, so `apt-get` inside the build uses the same mirror.
# Cached: does nothing when both images exist (--force rebuilds them). Needs root (debootstrap).
# Usage: CONTAINERS_CONF=docker/podman/containers.conf docker/podman/make-base-image.sh [--force]
set -euo pipefail

suite=bookworm
full_name=docker.io/library/debian:$suite
slim_name=docker.io/library/debian:$suite-slim

if [ "${1:-}" != "--force" ] && podman image exists "$full_name" &&
  podman image exists "$slim_name"; then
  echo "make-base-image: $full_name and $slim_name present"
  exit 0
fi

# The apt source files of the host that point at Debian itself (not third-party repositories,
# not disabled files): sources.list, sources.list.d/*.list and *.sources.
debian_source_files() {
  local f
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] || continue
    grep -Eqs '^[^#]*(deb|URIs:).*/debian(/| |$)' "$f" && echo "$f"
  done
}

# The first mirror URI serving the plain suite (not -security/-updates), read from those files.
debian_mirror() {
  local f
  for f in $(debian_source_files); do
    case "$f" in
      *.sources)
        # deb822 stanzas: remember URIs, print it when the stanza's Suites list the plain suite.
        awk -v s="$suite" '
          /^[[:space:]]*$/ { uri = "" }
          /^URIs:/ { uri = $2 }
          /^Suites:/ { for (i = 2; i <= NF; i++) if ($i == s && uri != "") { print uri; exit } }
        ' "$f"
        ;;
      *)
        # one-line format: deb [options] URI suite components...
        awk -v s="$suite" '
          $1 == "deb" { sub(/\[[^]]*\][[:space:]]*/, ""); if ($3 == s) { print $2; exit } }
        ' "$f"
        ;;
    esac
  done | head -n 1
}

mirror=$(debian_mirror)
if [ -z "$mirror" ]; then
  echo "make-base-image: no Debian mirror for '$suite' in /etc/apt/sources.list*" >&2
  exit 2
fi
command -v debootstrap >/dev/null || {
  echo "make-base-image: debootstrap missing (apt-get install debootstrap)" >&2
  exit 2
}

work=$(mktemp -d /var/tmp/irpos-base.XXXXXX)
trap 'rm -rf "$work"' EXIT
root=$work/rootfs
echo "make-base-image: debootstrap $suite from $mirror (a few minutes)"
debootstrap --variant=minbase "$suite" "$root" "$mirror" >"$work/debootstrap.log" 2>&1 || {
  tail -n 30 "$work/debootstrap.log" >&2
  exit 1
}

# apt inside the images: exactly the host's Debian sources (mirror, updates, security).
rm -f "$root/etc/apt/sources.list"
for f in $(debian_source_files); do
  case "$f" in
    /etc/apt/sources.list) cp "$f" "$root/etc/apt/sources.list" ;;
    *) cp "$f" "$root/etc/apt/sources.list.d/" ;;
  esac
done
# Like Debian's official images: no recommends, no package caches or lists kept in layers.
cat >"$root/etc/apt/apt.conf.d/docker-no-recommends" <<'CONF'
APT::Install-Recommends "false";
APT::Install-Suggests "false";
CONF
cat >"$root/etc/apt/apt.conf.d/docker-clean" <<'CONF'
DPkg::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
Dir::Cache::pkgcache "";
Dir::Cache::srcpkgcache "";
CONF
rm -rf "$root"/var/lib/apt/lists/* "$root"/var/cache/apt/*.bin "$root"/var/log/*.log
: >"$root/etc/hostname"
: >"$root/etc/resolv.conf"

import() {  # import ROOTFS NAME
  tar --numeric-owner -C "$1" -c . |
    podman import --quiet --change 'CMD ["bash"]' --change 'ENV LANG=C.UTF-8' - "$2" >/dev/null
  echo "make-base-image: $2 ($(podman image inspect --format '{{.Size}}' "$2") bytes)"
}
import "$root" "$full_name"

# The slim variant: same packages, minus what a service image never reads.
cat >"$root/etc/dpkg/dpkg.cfg.d/docker-slim" <<'CONF'
path-exclude /usr/share/doc/*
path-include /usr/share/doc/*/copyright
path-exclude /usr/share/man/*
path-exclude /usr/share/info/*
path-exclude /usr/share/locale/*
path-include /usr/share/locale/locale.alias
path-exclude /usr/share/lintian/*
CONF
find "$root/usr/share/doc" -mindepth 1 -not -name copyright -not -type d -delete
find "$root/usr/share/doc" -mindepth 1 -type d -empty -delete
rm -rf "$root"/usr/share/man/* "$root"/usr/share/info/* "$root"/usr/share/lintian/*
find "$root/usr/share/locale" -mindepth 1 -maxdepth 1 -not -name locale.alias -exec rm -rf {} +
import "$root" "$slim_name"
