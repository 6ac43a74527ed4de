#!/usr/bin/env bash
# Every Python file of the tree passes pyflakes (Debian python3-pyflakes, deploy/packages.txt):
# no unused import or variable, no undefined name, no f-string without a placeholder. Lists what
# pyflakes finds and fails on any of it.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
PY=/usr/bin/python3
"$PY" -c "import pyflakes" 2> /dev/null || {
  echo "pyflakes_check: pyflakes is not installed for $PY (apt-get install python3-pyflakes)" >&2
  exit 2
}
# Tracked files and new ones not yet added (but not what .gitignore leaves out, e.g. build/).
mapfile -t files < <(git ls-files --cached --others --exclude-standard '*.py' | sort -u |
  while read -r f; do [[ -f "$f" ]] && echo "$f"; done)
((${#files[@]} > 0)) || { echo "pyflakes_check: no Python files found under $ROOT (not a git checkout?)" >&2; exit 2; }
if ! out="$(PYTHONDONTWRITEBYTECODE=1 "$PY" -m pyflakes "${files[@]}" 2>&1)"; then
  echo "$out" >&2
  echo "pyflakes_check: $(grep -c . <<<"$out") warning(s) in ${#files[@]} Python files" >&2
  exit 1
fi
if [[ -n "$out" ]]; then
  echo "$out" >&2
  echo "pyflakes_check: pyflakes printed warnings" >&2
  exit 1
fi
echo "pyflakes_check: ${#files[@]} Python files pass pyflakes"
