#!/usr/bin/env bash
# Configures and builds irpos into build/ (binaries in build/bin/), warnings as errors.
# Usage: scripts/build.sh [extra cmake -D options]
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DIRPOS_WERROR=ON "$@"
cmake --build build -j "$(nproc)"
