#!/usr/bin/env bash
# Installs every Debian package irpos needs to build, run and test.
# Idempotent and quick when everything is present: apt is only called for what is missing.
# Works on a bare Debian 12 (bookworm) as root, or through sudo.
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config git ca-certificates clang-format
  # libFuzzer targets (scripts/fuzz.sh): clang and its runtimes (libclang_rt.fuzzer, asan, ubsan
  # are in libclang-rt-dev, only a Recommends of clang)
  clang libclang-rt-dev
  # vision core
  libopencv-dev libeigen3-dev
  # gst: sources: the GStreamer elements the tests build pipelines of (videotestsrc, videoconvert,
  # appsink); a vehicle adds its camera's plugin (rtsp: gstreamer1.0-plugins-good)
  gstreamer1.0-plugins-base
  # tools: CLI, config, JSON output, logging
  libcli11-dev libyaml-cpp-dev nlohmann-json3-dev libspdlog-dev libfmt-dev
  # tests and benchmarks (python3: scripts/bench-summary.py)
  libgtest-dev libgmock-dev libbenchmark-dev python3
  # independent renderer of tests/external_render (frames not made by our simulator)
  python3-numpy
  # DDS: Fast DDS (service/dds, code generated with fastddsgen), Cyclone DDS (interop test)
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools cyclonedds-dev cyclonedds-tools
  # DDS Security: scripts/irpos-keystore (openssl), enclave checks (libssl-dev: OpenSSL::Crypto)
  openssl libssl-dev
  # CAN bridge system test: a real kernel with SocketCAN/vcan as a process (user-mode-linux),
  # insmod of its modules (kmod), candump/cansend (can-utils); see DEVELOPERS.md
  user-mode-linux kmod can-utils
  # systemd-analyze verify of the units in deploy/systemd (unit test irpos_systemd_units_verify)
  systemd
  # dashboard: Boost.Beast/Asio, header-only (Boost 1.74, Debian's default)
  libboost-dev
  # dashboard browser test (tests/system/dashboard): playwright-core drives Debian's Chromium;
  # curl (and openssl s_client) check the dashboard's HTTPS as independent clients
  chromium curl
)

# Runtimes that may come from elsewhere than Debian (e.g. NodeSource's nodejs ships npm): only
# installed when the command is missing.
command -v java >/dev/null 2>&1 || packages+=(default-jre-headless)  # fastddsgen
command -v npm >/dev/null 2>&1 || packages+=(nodejs npm)             # browser tests

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
