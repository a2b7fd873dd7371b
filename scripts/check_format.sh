#!/usr/bin/env bash
# ctest `format`: every C++ source descry keeps (include/, examples/, tests/, bench/) is formatted
# as .clang-format says, checked with Debian's clang-format 14. Prints the files that are not and
# fails; `scripts/check_format.sh --fix` rewrites them. Exit 77 (ctest: skipped) if clang-format-14
# is missing. A block that reads better unformatted (a table) is wrapped in
# `// clang-format off` / `// clang-format on`, with a line saying why.
set -euo pipefail
cd "$(dirname "$0")/.."
cf="${DESCRY_CLANG_FORMAT:-clang-format-14}"
command -v "$cf" >/dev/null || { echo "check_format: $cf not found (apt-get install clang-format-14): skipped"; exit 77; }
mapfile -t files < <(git ls-files 'include/*.hpp' 'examples/*.cpp' 'examples/*.hpp' 'tests/*.cpp' 'tests/*.hpp' \
                                  'bench/*.cpp' 'bench/*.hpp' 2>/dev/null || find include examples tests bench -name '*.[ch]pp')
if [ "${1:-}" = "--fix" ]; then
  "$cf" -i "${files[@]}"
  exit 0
fi
# One clang-format run over every file (a process per file took ~30 s): it names each file that
# differs in its "FILE:LINE:COL: error: code should be clang-formatted" lines.
mapfile -t bad < <("$cf" --dry-run --Werror "${files[@]}" 2>&1 | sed -n 's/^\([^:]*\):[0-9]*:[0-9]*: error: code should be clang-formatted.*/\1/p' | sort -u)
checked=${#files[@]}
if [ ${#bad[@]} -gt 0 ]; then
  printf 'check_format: not formatted (run %s -i FILE):\n' "$cf"
  printf '  %s\n' "${bad[@]}"
  exit 1
fi
echo "check_format: $checked files checked, all formatted"
