#!/usr/bin/env bash
# Quick start 2 (and CI): installs the dependencies, checks the formatting, builds with warnings
# as errors and runs every test (unit, integration, system; ctest -L unit or -L integration for
# one kind). When asked, then: the ASan + UBSan run of the unit and integration tests
# (scripts/sanitize.sh asan), every fuzz target for a short fixed time over its corpus in the
# same clang build (scripts/fuzz.sh) and the TSan run of the threaded parts (scripts/sanitize.sh
# tsan). Arguments go to the first ctest. DEVELOPERS.md has what each step costs and buys, and
# why the clang runs are not on by default yet.
# Environment: IRPOS_SANITIZE=1 adds both sanitizer runs, IRPOS_FUZZ_SECONDS=N fuzzes each
# target N s (CI's intended value: 20; the committed corpora are replayed by ctest's
# fuzz_corpus.* tests of the GCC build in any case).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/check-format.sh
scripts/build.sh
(cd build && ctest --output-on-failure -j "$(nproc)" "$@")
sanitize=${IRPOS_SANITIZE:-0}
fuzz_seconds=${IRPOS_FUZZ_SECONDS:-0}
# The fuzz targets are built in build-asan/ too: after the asan run only they are compiled.
if [ "$sanitize" != 0 ]; then scripts/sanitize.sh asan; fi
if [ "$fuzz_seconds" != 0 ]; then scripts/fuzz.sh "$fuzz_seconds"; fi
if [ "$sanitize" != 0 ]; then scripts/sanitize.sh tsan; fi
