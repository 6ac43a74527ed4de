#!/usr/bin/env bash
# The main job: installs what is missing and builds, trains on configs/default.pbtxt with the
# learner plus actors over DDS on this machine (truav-launch; one actor per spare core), then
# evaluates the run's policy over 1000 episodes from Table 2's random initial states: policy.bin,
# the policy that met the criterion or else the best validated one (checkpoint.bin's without a
# criterion).
# The learner stops as soon as its policy meets the success criterion on a validation set
# (dist.stop_at_criterion). Results in runs/<name>/: config.pbtxt, checkpoint.bin, metrics.csv,
# validation.csv (every check), criterion.json (the check that met it, or the last, and the best),
# policy.bin (the policy that met it, or the best validated one),
# training.png, logs/, policies/ (the policy every dist.keep_policy_every_iterations), eval/
# (summary.json, steps.csv, plot.png). The last line says whether the controller meets the
# criterion on the test set and how long training took to meet it.
# Usage: deploy/run.sh [run name] [extra truav-launch flags, e.g. --actors 2 --domain 7]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$ROOT/deploy/setup.sh"
cd "$ROOT"
NAME="${1:-default-$(date +%Y%m%d-%H%M%S)}"
shift || true
RUN="$ROOT/runs/$NAME"
CONFIG="${TRUAV_CONFIG:-configs/default.pbtxt}"
if [[ -e "$RUN" ]]; then
  echo "[run] $RUN exists: pick another name, or resume it with" >&2
  echo "      build/bin/truav-launch --config $RUN/config.pbtxt --run-dir $RUN --resume" >&2
  exit 2
fi
mkdir -p "$ROOT/runs"
echo "[run] training on $CONFIG into $RUN (Ctrl-C stops with a checkpoint)"
"$ROOT/build/bin/truav-launch" --config "$CONFIG" --run-dir "$RUN" "$@"
/usr/bin/python3 "$ROOT/deploy/plot_metrics.py" "$RUN/metrics.csv" "$RUN/training.png"
POLICY="$RUN/policy.bin"
[[ -e "$POLICY" ]] || POLICY="$RUN/checkpoint.bin"
echo "[run] evaluating $(basename "$POLICY") over 1000 episodes (test seed 0)"
"$ROOT/build/bin/truav-eval" --policy "$POLICY" --config "$CONFIG" \
  --episodes 1000 --seed 0 --out "$RUN/eval" --plot --log-level warn
# verdict.py lists the results that exist (no policy.bin or criterion.json when the run had no
# criterion), then judges.
PYTHONPATH="$ROOT/deploy${PYTHONPATH:+:$PYTHONPATH}" /usr/bin/python3 -B -m verdict "$RUN"
