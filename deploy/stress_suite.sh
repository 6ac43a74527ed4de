#!/usr/bin/env bash
# Runs the whole suite N times in a row (default 20) as deploy/test.sh runs it (ctest -j 2), on a
# machine loaded by `stress-ng --cpu <load>` (default: one busy worker per core), and stops at
# the first failing run. Shows that the suite does not depend on an idle machine.
# Usage: deploy/stress_suite.sh [runs] [stress-ng cpu workers] [ctest arguments, e.g. -LE netns]
# Output: one line per run (pass/fail, seconds); the failing run's log is kept and named.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
RUNS="${1:-20}"
LOAD="${2:-$(nproc)}"
shift $(($# < 2 ? $# : 2))
if ! [[ "$RUNS" =~ ^[1-9][0-9]*$ && "$LOAD" =~ ^[0-9]+$ ]]; then
  echo "deploy/stress_suite.sh: runs must be a positive integer and the load a count of" \
       "workers (got '$RUNS' '$LOAD')" >&2
  exit 2
fi
"$ROOT/deploy/install_packages.sh" stress-ng
"$ROOT/deploy/test.sh" -N > /dev/null  # build first, unloaded, and list the tests
LOGDIR="$(mktemp -d "${TMPDIR:-/tmp}/truav-stress.XXXXXX")"
STRESS_PID=""
cleanup() { if [[ -n "$STRESS_PID" ]]; then kill "$STRESS_PID" 2> /dev/null || true; wait "$STRESS_PID" 2> /dev/null || true; fi; }
trap cleanup EXIT
if [[ "$LOAD" -gt 0 ]]; then
  stress-ng --cpu "$LOAD" --timeout 0 --quiet &
  STRESS_PID=$!
fi
echo "suite x $RUNS under stress-ng --cpu $LOAD${*:+, ctest $*} (logs in $LOGDIR)"
for ((i = 1; i <= RUNS; ++i)); do
  start=$(date +%s)
  if "$ROOT/deploy/test.sh" "$@" > "$LOGDIR/run$i.log" 2>&1; then
    result=pass
  else
    result=FAIL
  fi
  summary="$(grep -E 'tests passed|tests failed' "$LOGDIR/run$i.log" | tail -1 || true)"
  echo "run $i/$RUNS: $result in $(( $(date +%s) - start )) s: $summary"
  if [[ "$result" == FAIL ]]; then
    grep -E '^\s+[0-9]+ - ' "$LOGDIR/run$i.log" >&2 || true
    echo "the failing run's log: $LOGDIR/run$i.log" >&2
    exit 1
  fi
  rm -f "$LOGDIR/run$i.log"
done
rmdir "$LOGDIR" 2> /dev/null || true
echo "all $RUNS runs passed"
