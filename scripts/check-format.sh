#!/usr/bin/env bash
# Checks that every tracked C/C++ source is formatted as the repo's .clang-format says (Debian's
# clang-format, installed by scripts/install-deps.sh). Names each file that is not, and exits 1.
# Fix: clang-format -i FILE... (or scripts/check-format.sh --fix to reformat them all).
set -euo pipefail
cd "$(dirname "$0")/.."

fix=0
if [ "${1:-}" = "--fix" ]; then fix=1; fi

mapfile -t files < <(git ls-files -- '*.c' '*.h' '*.cc' '*.cpp' '*.hpp' '*.cxx' '*.hxx' \
                       ':!:dashboard/web/vendor/*')
if [ ${#files[@]} -eq 0 ]; then
  echo "check-format: no tracked C/C++ sources" >&2
  exit 1
fi

if [ "$fix" -eq 1 ]; then
  clang-format -i --style=file "${files[@]}"
  echo "check-format: reformatted ${#files[@]} files"
  exit 0
fi

# One clang-format run over all files; each difference is reported as "FILE:LINE:COL: error: ...".
out=$(clang-format --dry-run -Werror --style=file "${files[@]}" 2>&1) && rc=0 || rc=$?
mapfile -t bad < <(printf '%s\n' "$out" | sed -n 's/^\(.*\):[0-9]*:[0-9]*: error: .*/\1/p' | sort -u)
if [ "$rc" -ne 0 ] && [ ${#bad[@]} -eq 0 ]; then
  printf '%s\n' "$out" >&2
  echo "check-format: clang-format failed (exit $rc)" >&2
  exit 1
fi

if [ ${#bad[@]} -gt 0 ]; then
  echo "check-format: ${#bad[@]} of ${#files[@]} files differ from .clang-format ($(clang-format --version | head -1)):" >&2
  printf '  %s\n' "${bad[@]}" >&2
  echo "check-format: fix with: clang-format -i ${bad[*]}" >&2
  exit 1
fi
echo "check-format: ${#files[@]} files formatted as .clang-format says"
