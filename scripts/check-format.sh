#!/usr/bin/env bash
# Fails (exit 1, naming the files) when a C++ file tracked by git is not laid
# out as .clang-format says; `scripts/check-format.sh --fix` rewrites them.
set -euo pipefail
cd "$(dirname "$0")/.."
CLANG_FORMAT=${CLANG_FORMAT:-clang-format}
if git rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h' '*.cc')
else  # a source tree without git: the same folders
  mapfile -t files < <(find src apps tests bench fuzz examples -name '*.[ch]pp' 2> /dev/null | sort)
fi
if [ "${1:-}" = "--fix" ]; then
  "$CLANG_FORMAT" -i "${files[@]}"
  exit 0
fi
# One run over every file (a second); file by file only to name the culprits.
if "$CLANG_FORMAT" --dry-run --Werror "${files[@]}" > /dev/null 2>&1; then
  echo "check-format: ${#files[@]} files formatted"
  exit 0
fi
bad=()
for f in "${files[@]}"; do
  if ! "$CLANG_FORMAT" --dry-run --Werror "$f" > /dev/null 2>&1; then bad+=("$f"); fi
done
if [ ${#bad[@]} -gt 0 ]; then
  echo "check-format: ${#bad[@]} file(s) not formatted (run scripts/check-format.sh --fix):" >&2
  printf '  %s\n' "${bad[@]}" >&2
fi
exit 1
