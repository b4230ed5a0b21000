#!/usr/bin/env bash
# Configures and builds irpos into build/ (binaries in build/bin/), warnings as errors.
# Usage: scripts/build.sh [extra cmake -D options]
set -euo pipefail
cd "$(dirname "$0")/.."
# ccache when it is installed, unless IRPOS_CCACHE=0 (a CI that keeps its folder rebuilds fast).
launcher=()
if [ "${IRPOS_CCACHE:-1}" != 0 ] && command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DIRPOS_WERROR=ON "${launcher[@]}" "$@"
cmake --build build -j "$(nproc)"
