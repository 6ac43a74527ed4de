#!/usr/bin/env bash
# Every C++ file of the tree follows .clang-format: lists the files that do not (and the first
# lines clang-format would change) and fails. Fix with:
#   git ls-files '*.cc' '*.h' | xargs clang-format -i
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
command -v clang-format > /dev/null || { echo "format_check: clang-format is not installed" >&2; exit 2; }
mapfile -t files < <(git ls-files '*.cc' '*.h')
((${#files[@]} > 0)) || { echo "format_check: no C++ files found under $ROOT (not a git checkout?)" >&2; exit 2; }
bad=0
for f in "${files[@]}"; do
  if ! clang-format --dry-run -Werror "$f" > /dev/null 2>&1; then
    echo "not formatted: $f" >&2
    clang-format "$f" | diff -u "$f" - | sed -n '3,12p' >&2 || true
    bad=$((bad + 1))
  fi
done
if ((bad > 0)); then
  echo "format_check: $bad of ${#files[@]} files differ from .clang-format" >&2
  exit 1
fi
echo "format_check: ${#files[@]} files follow .clang-format"
