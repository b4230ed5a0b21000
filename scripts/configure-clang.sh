#!/usr/bin/env bash
# Configures a clang build folder for scripts/sanitize.sh and scripts/fuzz.sh (one place, so
# both use the same folder and flags and a fuzz run after the asan run compiles nothing again).
# Usage: scripts/configure-clang.sh asan|tsan
#   asan  build-asan/: ASan + UBSan with libFuzzer's coverage (IRPOS_FUZZ=ON: every object is
#         built with -fsanitize=fuzzer-no-link,address,undefined); the unit tests link ASan and
#         UBSan only, the fuzz targets libFuzzer too. The coverage hooks cost the unit tests a
#         little speed and save a second build of the same libraries (DEVELOPERS.md).
#   tsan  build-tsan/: TSan.
# Both: Debian's clang 14 at -O1 with line tables only (-gline-tables-only: a sanitizer's stack
# still names file and line, without the full debug info that costs compile and link time),
# tests on, benchmarks and system tests off, warnings as errors (as the GCC build: clang 14
# warns where GCC does not, and a warning of one compiler is as much a defect as one of the
# other).
# Environment: IRPOS_CCACHE=0 without ccache.
set -euo pipefail
cd "$(dirname "$0")/.."
case ${1:-} in
  asan) dir=build-asan; instrument=(-DIRPOS_FUZZ=ON -DIRPOS_SANITIZE=) ;;
  tsan) dir=build-tsan; instrument=(-DIRPOS_FUZZ=OFF -DIRPOS_SANITIZE=thread) ;;
  *) echo "configure-clang: asan or tsan, not '${1:-}'" >&2; exit 2 ;;
esac
launcher=()
if [ "${IRPOS_CCACHE:-1}" != 0 ] && command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DIRPOS_WERROR=ON "${launcher[@]}" \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 "${instrument[@]}" \
  -DIRPOS_BUILD_TESTS=ON -DIRPOS_BUILD_BENCH=OFF -DIRPOS_BUILD_SYSTEM_TESTS=OFF \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
  >"$dir.configure.log" 2>&1 || { cat "$dir.configure.log" >&2; exit 1; }
