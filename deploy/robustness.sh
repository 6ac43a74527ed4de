#!/usr/bin/env bash
# Evaluates one controller on every robustness case (docs/robustness.md) and prints the table,
# with the bar of each case: >= 95 % success and every mean |final angle| < 3 deg; the nominal
# task >= 99 %.
# Usage: deploy/robustness.sh OUT_DIR [--seed N] [--episodes N] CONTROLLER...
#   --seed: the initial states' seed (default 0); --episodes: per case (default 1000, the bar's)
#   CONTROLLER: --policy FILE (a policy or learner checkpoint) or --controller pid
# Writes OUT_DIR/<case>/summary.json (and truav-eval's other files) for each case and
# OUT_DIR/table.md. truav-eval is looked up in TRUAV_BUILD_DIR (default build/).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
usage() {
  echo "usage: deploy/robustness.sh OUT_DIR [--seed N] [--episodes N] --policy FILE | --controller pid" >&2
  exit 2
}
(($# >= 3)) || usage
OUT="$1"
shift
SEED=0
EPISODES=1000
while [[ "${1:-}" == "--seed" || "${1:-}" == "--episodes" ]]; do
  if (($# < 2)); then
    echo "deploy/robustness.sh: $1 needs a value" >&2
    exit 2
  fi
  case "$1" in
    --seed) SEED="$2" ;;
    --episodes) EPISODES="$2" ;;
  esac
  shift 2
done
if ! [[ "$SEED" =~ ^[0-9]+$ && "$EPISODES" =~ ^[1-9][0-9]*$ ]]; then
  echo "deploy/robustness.sh: --seed must be an integer >= 0 and --episodes one >= 1 (got '$SEED', '$EPISODES')" >&2
  exit 2
fi
(($# >= 2)) || usage
EVAL="$(/usr/bin/python3 "$ROOT/deploy/truavlib/tools.py" truav-eval "${TRUAV_BUILD_DIR:-$ROOT/build}")" || {
  echo "deploy/robustness.sh: no truav-eval (run deploy/setup.sh)" >&2; exit 2; }
mkdir -p "$OUT"
# name | config | extra truav-eval flags
CASES=(
  "nominal|configs/cases/nominal.pbtxt|"
  "mass_0.7|configs/cases/nominal.pbtxt|--mass-scale 0.7"
  "mass_1.3|configs/cases/nominal.pbtxt|--mass-scale 1.3"
  "wheelbase_0.7|configs/cases/nominal.pbtxt|--wheelbase-scale 0.7"
  "wheelbase_1.5|configs/cases/nominal.pbtxt|--wheelbase-scale 1.5"
  "tilt_linear|configs/cases/nominal.pbtxt|--tilt-schedule linear"
  "tilt_power|configs/cases/nominal.pbtxt|--tilt-schedule power"
  "tilt_sine|configs/cases/nominal.pbtxt|--tilt-schedule sine"
  "tilt_quadratic|configs/cases/nominal.pbtxt|--tilt-schedule quadratic"
  "turbulence_moderate|configs/cases/turbulence_moderate.pbtxt|"
  "sensor_noise|configs/cases/sensor_noise.pbtxt|"
  "motor_70|configs/cases/motor_70.pbtxt|"
)
i=0
for c in "${CASES[@]}"; do
  IFS='|' read -r name config extra <<<"$c"
  i=$((i + 1))
  echo "[robustness] $i/${#CASES[@]} $name" >&2
  # shellcheck disable=SC2086
  "$EVAL" "$@" --config "$ROOT/$config" $extra --episodes "$EPISODES" --seed "$SEED" \
    --out "$OUT/$name" --force --log-level warn --csv-episodes 0
done
/usr/bin/python3 "$ROOT/deploy/robustness_table.py" "$OUT" | tee "$OUT/table.md"
