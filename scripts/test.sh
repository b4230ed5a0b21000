#!/usr/bin/env bash
# Quick start 2 (and CI): installs the dependencies, checks the formatting, builds with warnings
# as errors and runs every test (unit and integration; ctest -L unit or -L integration for one
# kind), then the fuzz targets for a short time each (scripts/fuzz.sh) and, when asked, the
# sanitizer runs (scripts/sanitize.sh). Arguments go to the first ctest. DEVELOPERS.md has what
# each step costs.
# Environment: IRPOS_SANITIZE=1 adds the sanitizer runs (off by default until a full run has
# been timed inside CI's budget: DEVELOPERS.md), IRPOS_FUZZ_SECONDS=0 skips the fuzzing
# (default 20 s per target).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/check-format.sh
scripts/build.sh
(cd build && ctest --output-on-failure -j "$(nproc)" "$@")
if [ "${IRPOS_SANITIZE:-0}" != 0 ]; then scripts/sanitize.sh; fi
if [ "${IRPOS_FUZZ_SECONDS:-20}" != 0 ]; then scripts/fuzz.sh "${IRPOS_FUZZ_SECONDS:-20}"; fi
