#!/usr/bin/env bash
# Evaluates one controller on every robustness case (docs/robustness.md) and prints the table,
# with the bar of each case. The cases and their bar are one list, deploy/truavlib/cases.py
# (>= 95 % success and every mean |final angle| < 3 deg; the nominal task >= 99 %).
# Usage: deploy/robustness.sh OUT_DIR [--seed N] [--episodes N] [--ceilings FILE] CONTROLLER...
#   --seed: the initial states' seed (default 0); --episodes: per case (default 1000, the bar's)
#   --ceilings: deploy/ceilings.sh's ceilings.json (same seed and episodes): the table then has
#   each case's ceiling and judges the bar held to it
#   CONTROLLER: --policy FILE (a policy or learner checkpoint) or --controller pid
# Writes OUT_DIR/<case>/summary.json (and truav-eval's other files) for each case and
# OUT_DIR/table.md. truav-eval is looked up in TRUAV_BUILD_DIR (default build/).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
usage() {
  echo "usage: deploy/robustness.sh OUT_DIR [--seed N] [--episodes N] [--ceilings FILE] --policy FILE | --controller pid" >&2
  exit 2
}
(($# >= 3)) || usage
OUT="$1"
shift
SEED=0
EPISODES=1000
CEILINGS=()
while [[ "${1:-}" == "--seed" || "${1:-}" == "--episodes" || "${1:-}" == "--ceilings" ]]; do
  if (($# < 2)); then
    echo "deploy/robustness.sh: $1 needs a value" >&2
    exit 2
  fi
  case "$1" in
    --seed) SEED="$2" ;;
    --episodes) EPISODES="$2" ;;
    --ceilings) CEILINGS=("$2") ;;
  esac
  shift 2
done
if ! [[ "$SEED" =~ ^[0-9]+$ && "$EPISODES" =~ ^[1-9][0-9]*$ ]]; then
  echo "deploy/robustness.sh: --seed must be an integer >= 0 and --episodes one >= 1 (got '$SEED', '$EPISODES')" >&2
  exit 2
fi
(($# >= 2)) || usage
if ((${#CEILINGS[@]} > 0)) && [[ ! -f "${CEILINGS[0]}" ]]; then
  echo "deploy/robustness.sh: --ceilings ${CEILINGS[0]}: no such file" >&2
  exit 2
fi
# The Python tools of deploy/ run as modules of it, without writing bytecode into the checkout.
py() { PYTHONPATH="$ROOT/deploy${PYTHONPATH:+:$PYTHONPATH}" /usr/bin/python3 -B -m "$@"; }
EVAL="$(py truavlib.tools truav-eval "${TRUAV_BUILD_DIR:-$ROOT/build}")" || {
  echo "deploy/robustness.sh: no truav-eval (run deploy/setup.sh)" >&2; exit 2; }
# name|config|extra truav-eval flags, one case a line
mapfile -t CASES < <(py truavlib.cases)
((${#CASES[@]} > 0)) || { echo "deploy/robustness.sh: truavlib.cases listed no case" >&2; exit 2; }
mkdir -p "$OUT"
i=0
for c in "${CASES[@]}"; do
  IFS='|' read -r name config extra <<<"$c"
  i=$((i + 1))
  echo "[robustness] $i/${#CASES[@]} $name" >&2
  # shellcheck disable=SC2086
  "$EVAL" "$@" --config "$ROOT/$config" $extra --episodes "$EPISODES" --seed "$SEED" \
    --out "$OUT/$name" --force --log-level warn --csv-episodes 0
done
py robustness_table "$OUT" "${CEILINGS[@]}" | tee "$OUT/table.md"
