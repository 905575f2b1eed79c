#!/usr/bin/env bash
# Fails when a C++ file of the project is not formatted as .clang-format says.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
mapfile -t files < <(git ls-files '*.h' '*.cc' 2>/dev/null || find engine widgets app tests -name '*.h' -o -name '*.cc')
[ ${#files[@]} -gt 0 ] || exit 0
if ! clang-format --dry-run -Werror "${files[@]}" 2>/tmp/viewseq-format.log; then
  grep -o '^[^:]*:' /tmp/viewseq-format.log | sort -u | head -20
  echo "check-format: the files above are not formatted; run: clang-format -i FILES" >&2
  exit 1
fi
echo "check-format: ${#files[@]} files formatted"
