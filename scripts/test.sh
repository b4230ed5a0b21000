#!/usr/bin/env bash
# Quick start 2 (and CI): installs the dependencies, checks the formatting, builds with warnings
# as errors and runs every test (unit and integration; ctest -L unit or -L integration for one
# kind), then, when asked, the fuzz targets for a short time each (scripts/fuzz.sh) and the
# sanitizer runs (scripts/sanitize.sh). Arguments go to the first ctest. DEVELOPERS.md has what
# each step costs.
# Environment: IRPOS_SANITIZE=1 adds the sanitizer runs (off by default until a full run has
# been timed inside CI's budget: DEVELOPERS.md), IRPOS_FUZZ_SECONDS=N fuzzes each target N s
# (off by default: the clang build costs ~5.5 min of 2 cores without ccache, docs/fuzzing.md;
# the committed fuzz corpora are replayed by ctest's fuzz_corpus.* tests in any case).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/check-format.sh
scripts/build.sh
(cd build && ctest --output-on-failure -j "$(nproc)" "$@")
if [ "${IRPOS_SANITIZE:-0}" != 0 ]; then scripts/sanitize.sh; fi
if [ "${IRPOS_FUZZ_SECONDS:-0}" != 0 ]; then scripts/fuzz.sh "${IRPOS_FUZZ_SECONDS}"; fi
