#!/usr/bin/env bash
# Quick start 2 (and CI): installs the dependencies, checks the formatting, builds with warnings
# as errors and runs every test (unit, integration, system; ctest -L unit or -L integration for
# one kind). Then, with IRPOS_SANITIZE=1, with clang: the ASan + UBSan run of the unit and integration tests
# (scripts/sanitize.sh asan), every fuzz target for a short fixed time over its corpus in the
# same clang build (scripts/fuzz.sh) and the TSan run of the threaded parts (scripts/sanitize.sh
# tsan). Arguments go to the first ctest. DEVELOPERS.md has what each step costs and buys.
# Environment: IRPOS_SANITIZE=1 adds the clang runs (~34 min on a cold 2-core machine; .ci/run,
# CI's entry point, sets it);
# IRPOS_FUZZ_SECONDS=N fuzzes each target N s (default 20; 0: the committed inputs are
# replayed, nothing fuzzed; they are replayed by ctest's fuzz_corpus.* tests of the GCC build
# in any case).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
# A fresh run writes ~9 GB (build/ ~6.7, build-asan/ ~1.6): a short disk is named up front, not
# left to surface as unrelated test failures ("No space left on device") twenty minutes in.
free_gb=$(df -Pk . | awk 'NR == 2 { printf "%d", $4 / 1048576 }')
if [ "${free_gb:-0}" -lt 10 ]; then
  echo "test.sh: warning: only ${free_gb} GB free in $PWD; a fresh build and test run writes ~9 GB" >&2
fi
scripts/check-format.sh
scripts/build.sh
(cd build && ctest --output-on-failure -j "$(nproc)" "$@")
if [ "${IRPOS_SANITIZE:-0}" = 0 ]; then exit 0; fi
# The fuzz targets are built in build-asan/ too: after the asan run only they are compiled.
scripts/sanitize.sh asan
scripts/fuzz.sh "${IRPOS_FUZZ_SECONDS:-20}"
scripts/sanitize.sh tsan
