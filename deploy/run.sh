#!/usr/bin/env bash
# The main job. Installs what is missing, builds, then evaluates the classical PID baseline over
# 1000 episodes from Table 2's random initial states (training by the distributed learner takes
# its place when it lands). Results: runs/<name>/ (summary.json, steps.csv, plot.png).
# Usage: deploy/run.sh [run name]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$ROOT/deploy/setup.sh"
cd "$ROOT"
NAME="${1:-baseline-pid-$(date +%Y%m%d-%H%M%S)}"
OUT="$ROOT/runs/$NAME"
if [[ -e "$OUT" ]]; then
  echo "[run] $OUT exists; choose another run name" >&2
  exit 2
fi
"$ROOT/build/learner/truav-eval" --controller pid --config configs/paper.pbtxt --episodes 1000 \
  --seed 0 --out "$OUT" --plot
echo "[run] results in $OUT: summary.json, steps.csv, plot.png, config.pbtxt"
