#!/usr/bin/env bash
# The main job: installs what is missing and builds, trains on configs/default.pbtxt with the
# learner plus actors over DDS on this machine (truav-launch; one actor per spare core), then
# evaluates the final policy over 1000 episodes from Table 2's random initial states.
# Results in runs/<name>/: config.pbtxt, checkpoint.bin, metrics.csv, training.png, logs/,
# policies/ (the policy every dist.keep_policy_every_iterations), criterion/ (deploy/criterion.py:
# when each kept policy first met issue 5's bar, criterion.png), eval/ (summary.json, steps.csv,
# plot.png).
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
  echo "      build/actor/truav-launch --config $RUN/config.pbtxt --run-dir $RUN --resume" >&2
  exit 2
fi
mkdir -p "$ROOT/runs"
echo "[run] training on $CONFIG into $RUN (Ctrl-C stops with a checkpoint)"
"$ROOT/build/actor/truav-launch" --config "$CONFIG" --run-dir "$RUN" "$@"
/usr/bin/python3 "$ROOT/deploy/plot_metrics.py" "$RUN/metrics.csv" "$RUN/training.png"
echo "[run] evaluating the trained policy over 1000 episodes"
"$ROOT/build/learner/truav-eval" --policy "$RUN/checkpoint.bin" --config "$CONFIG" \
  --episodes 1000 --seed 0 --out "$RUN/eval" --plot --log-level warn
/usr/bin/python3 - "$RUN/eval/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
a = {k: s[f"final_{k}_deg"]["mean_abs"] for k in ("roll", "pitch", "yaw")}
print(f"[run] success {100 * s['success_rate']:.1f} % of {s['episodes']} episodes; final "
      f"|roll| {a['roll']:.2f}, |pitch| {a['pitch']:.2f}, |yaw| {a['yaw']:.2f} deg (mean); "
      f"speed {s['final_speed_m_s']['mean']:.2f} m/s")
PY
if compgen -G "$RUN/policies/policy-*.bin" > /dev/null; then
  echo "[run] time to the success criterion: evaluating the policies kept during training"
  /usr/bin/python3 "$ROOT/deploy/criterion.py" "$RUN" --config "$CONFIG" --episodes 1000 --seed 0
fi
echo "[run] results in $RUN: metrics.csv, training.png, checkpoint.bin, policies/, criterion/criterion.png, logs/, eval/summary.json, eval/plot.png"
