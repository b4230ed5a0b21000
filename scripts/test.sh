#!/usr/bin/env bash
# Quick start 2 (and CI): installs the dependencies, builds with warnings as errors and runs
# every test (unit and integration; ctest -L unit or -L integration for one kind).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
cd build
ctest --output-on-failure -j "$(nproc)" "$@"
