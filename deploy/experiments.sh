#!/usr/bin/env bash
# truav: the paper's experiments (Section 4, Figures 5-15), reproduced end to end.
#
# Usage: deploy/experiments.sh [--quick] [--out DIR] [--keep-steps]
#   --quick       shrink everything (2 seeds, 120 iterations, 200 evaluation episodes, fewer
#                 scales) so the whole pipeline runs in minutes, for checking (15 min 16 s here
#                 with the robustness stage, while a ThreadSanitizer suite shared the machine)
#   --out DIR     output directory (default runs/experiments, or runs/experiments-quick with
#                 --quick)
#   --keep-steps  keep every evaluation's raw steps.csv (about 50 MB per 1000 episodes);
#                 by default each is reduced to steps_agg.csv + finals.csv and deleted
#
# What it runs (trainings one at a time, each with its own DDS domain and tag):
#   training  configs/compare/{proposed,standard,a2c,no_jitter,truav}.pbtxt (default.pbtxt's
#             hyperparameters, see the configs' comments) x seeds 1 2 3, each for default.pbtxt's
#             dist.max_iterations, as deploy/run.sh trains (the proposed runs keep their policy
#             every dist.keep_policy_every_iterations); and
#             configs/paper.pbtxt itself (Table 3, lr 1e-5) once, capped at PAPER_ITERS
#             iterations (of the paper's 8000), kept at 250/500/1000.
#   Fig. 5    training curves of every run (return and episode length per iteration)
#   criterion every kept policy of every proposed seed (deploy/criterion.py): the time to
#             the success bar (>= 99 % success, mean |final roll|, |pitch|, |yaw| < 2 deg)
#   Fig. 6    proposed seed 1 (and the capped paper run) evaluated at several kept policies
#   Fig. 7    jitter cost on/off: proposed vs no_jitter, throttle mean and spread per step
#   Fig. 8    tilt coefficient f(i) on/off: no_jitter vs standard (both without jitter cost)
#   Fig. 9    take-off mass x 0.6 .. 1.4, every seed's proposed policy, no retraining
#   Fig. 10-11 diagonal wheelbase x 0.3 .. 2.0, same policies
#   Fig. 12   the four tilt schedules of Eq. 12, same policies
#   Fig. 13-15 final Euler angles at step 200 and throttle energy: proposed, standard, A2C (every
#             seed) and the PID baseline, all from the same initial states (--seed 0)
#   robustness configs/robust.pbtxt trained for each seed (its own wall-time bound, 14 min), then
#             deploy/robustness_sweep.py: the robust controller (seed 1), the default controller
#             (truav seed 1), the paper's (proposed seed 1) and PID on every robustness case, each
#             swept to where it breaks (docs/robustness.md); its section ends report.md
# Every evaluation uses EPISODES (1000, as the paper) episodes from Table 2's random initial
# states with --seed 0. Then deploy/report.py writes DIR/plots/*.png, DIR/data/*.csv|json (the
# numbers behind each plot) and DIR/report.md.
#
# Layout of DIR: experiments.json (the parameters), configs/ (generated override configs),
# train/<method>_s<seed>/ (run directories; snapshots/iter_<K>.bin), eval/... (one truav-eval
# output each: summary.json, steps_agg.csv, finals.csv), logs/, plots/, data/, report.md.
# Resumable: rerun the same command; finished trainings (snapshots present) and evaluations
# (finals.csv present) are skipped, an interrupted training resumes from its checkpoint.
# Measured full run on a 2-core machine, before the robustness stage: 44 min 54 s (12 trainings
# of default.pbtxt's 750 iterations, 3-3.5 min each for PPO and under 1 min for A2C; the capped
# paper run about 5.5 min; about 95 evaluations and the criterion scans in about 4 min). The
# robustness stage adds three trainings bounded at 14 min each (configs/robust.pbtxt's
# dist.max_wall_time_s) and 176 sweep evaluations (about 3 min here for 1000 episodes each).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
PY=/usr/bin/python3
LAUNCH="$ROOT/build/bin/truav-launch"
EVAL="$ROOT/build/bin/truav-eval"

QUICK=0
OUT=""
KEEP=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --quick) QUICK=1 ;;
    --out) OUT="${2:?--out needs a directory}"; shift ;;
    --keep-steps) KEEP="--keep-steps" ;;
    -h|--help) sed -n '2,40p' "$0"; exit 0 ;;
    *) echo "experiments.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
  shift
done
for b in "$LAUNCH" "$EVAL"; do
  [[ -x "$b" ]] || { echo "experiments.sh: $b missing: cmake --build build -j2 --target truav-launch truav-eval" >&2; exit 1; }
done
"$PY" -c 'import numpy, matplotlib' 2>/dev/null || { echo "experiments.sh: $PY lacks numpy/matplotlib" >&2; exit 1; }

# config_int CONFIG FIELD: an integer field of a config, following its base chain (the child's
# value wins), e.g. dist's max_iterations.
config_int() {
  "$PY" - "$1" "$2" <<'PY'
import os, re, sys
p, field = sys.argv[1], sys.argv[2]
while p:
    t = re.sub(r"#.*", "", open(p).read())
    m = re.search(r"\b" + field + r"\s*:\s*(\d+)", t)
    if m:
        print(m.group(1)); sys.exit(0)
    b = re.search(r'^\s*base\s*:\s*"([^"]+)"', t, re.M)
    p = os.path.join(os.path.dirname(p), b.group(1)) if b else None
sys.exit("no " + field + " in " + sys.argv[1] + " or its bases")
PY
}
# The proposed runs keep their policy every KEEP_EVERY iterations (dist.keep_policy_every_iterations):
# Fig. 6's checkpoints and the time to the success criterion (deploy/criterion.py) come from them.
KEEP_EVERY=$(config_int configs/compare/proposed.pbtxt keep_policy_every_iterations)
[[ $KEEP_EVERY -gt 0 ]] || { echo "experiments.sh: configs/compare/proposed.pbtxt keeps no policies (dist.keep_policy_every_iterations 0)" >&2; exit 1; }

if [[ $QUICK == 1 ]]; then
  OUT="${OUT:-runs/experiments-quick}"
  ITERS=120
  SEEDS=(1 2)
  EPISODES=200
  CKPTS=($KEEP_EVERY $((2 * KEEP_EVERY)) $((4 * KEEP_EVERY)) $ITERS)
  PAPER_ITERS=60
  PAPER_CKPTS=(20 60)
  MASS=(0.6 0.8 1.0 1.1 1.2 1.4)
  WHEEL=(0.3 0.5 1.0 1.5 2.0)
else
  OUT="${OUT:-runs/experiments}"
  ITERS=$(config_int configs/compare/proposed.pbtxt max_iterations)
  SEEDS=(1 2 3)
  EPISODES=1000
  CKPTS=($KEEP_EVERY $((ITERS / 9 / KEEP_EVERY * KEEP_EVERY)) $((ITERS / 3 / KEEP_EVERY * KEEP_EVERY)) $ITERS)
  PAPER_ITERS=1000
  PAPER_CKPTS=(250 500 1000)
  MASS=(0.6 0.7 0.8 0.9 1.0 1.05 1.1 1.15 1.2 1.3 1.4)
  WHEEL=(0.3 0.4 0.5 0.7 0.85 1.0 1.15 1.3 1.5 2.0)
fi
for k in "${CKPTS[@]}"; do
  if (( k <= 0 || k > ITERS )) || { (( k != ITERS )) && (( k % KEEP_EVERY != 0 )); }; then
    echo "experiments.sh: Fig. 6 checkpoint $k is not a kept policy of a $ITERS-iteration run (dist.keep_policy_every_iterations $KEEP_EVERY)" >&2; exit 1
  fi
done
SCHEDULES=(linear power sine quadratic)
THREADS=$(nproc); (( THREADS > 2 )) && THREADS=2
METHODS=(proposed standard a2c no_jitter truav)
mkdir -p "$OUT"/{configs,train,eval,logs}
OUT="$(cd "$OUT" && pwd)"
T0=$(date +%s)
elapsed() { local s=$(( $(date +%s) - T0 )); printf '%dh%02dm%02ds' $((s / 3600)) $((s % 3600 / 60)) $((s % 60)); }
say() { echo "[exp $(date +%H:%M:%S) +$(elapsed)] $*"; }

# The parameters, for report.py.
"$PY" - "$OUT/experiments.json" <<PY
import json, sys
json.dump({
  "mode": "quick" if $QUICK else "full",
  "iterations": $ITERS, "seeds": [${SEEDS[*]/%/,}], "episodes": $EPISODES, "eval_seed": 0,
  "checkpoints": [${CKPTS[*]/%/,}], "paper_iterations": $PAPER_ITERS,
  "paper_checkpoints": [${PAPER_CKPTS[*]/%/,}],
  "mass_scales": "${MASS[*]}".split(), "wheelbase_scales": "${WHEEL[*]}".split(),
  "schedules": "${SCHEDULES[*]}".split(), "methods": "${METHODS[*]}".split(),
  "method_configs": {m: f"configs/compare/{m}.pbtxt" for m in "${METHODS[*]}".split()},
  "paper_config": "configs/paper.pbtxt",
}, open(sys.argv[1], "w"), indent=1)
PY

N_TRAIN=$(( (${#METHODS[@]} + 1) * ${#SEEDS[@]} + 1 ))
RUN_NO=0
LAUNCH_PID=""
trap 'if [[ -n "$LAUNCH_PID" ]]; then kill -TERM "$LAUNCH_PID" 2>/dev/null; wait "$LAUNCH_PID" 2>/dev/null; fi; echo "[exp] interrupted; rerun the same command to resume" >&2; exit 130' INT TERM

# train NAME CONFIG SEED TOTAL_ITERATIONS(0: keep the config's) ITERATIONS EXTRA_DIST
# Trains (or, after an interruption, resumes) to dist.max_iterations ITERATIONS and copies the
# final checkpoint to snapshots/iter_ITERATIONS.bin. Intermediate policies come from
# dist.keep_policy_every_iterations (policies/policy-NNNNNNN.bin, see policy_at).
train() {
  local name=$1 config=$2 seed=$3 total=$4 k=$5 extra=$6
  local dir="$OUT/train/$name" domain=$((40 + RUN_NO)) cfg resume s0
  RUN_NO=$((RUN_NO + 1))
  mkdir -p "$dir/snapshots"
  if [[ -s "$dir/snapshots/iter_$k.bin" ]]; then
    say "train $RUN_NO/$N_TRAIN $name: iteration $k done, skipped"; return 0
  fi
  cfg="$OUT/configs/${name}_to$k.pbtxt"
  {
    echo "# generated by deploy/experiments.sh: $config, seed $seed, trained to iteration $k"
    echo "base: \"$ROOT/$config\""
    # update_threads is not a hyperparameter (same update up to rounding): one per core, at most 2.
    if [[ $total -gt 0 ]]; then echo "learn { seed: $seed total_iterations: $total update_threads: $THREADS }"
    else echo "learn { seed: $seed update_threads: $THREADS }"; fi
    echo "dist { max_iterations: $k $extra }"
  } > "$cfg"
  resume=""; [[ -e "$dir/checkpoint.bin" ]] && resume="--resume"
  say "train $RUN_NO/$N_TRAIN $name ($config, seed $seed): to iteration $k ${resume:+(resuming)}"
  s0=$(date +%s)
  "$LAUNCH" --config "$cfg" --run-dir "$dir" --domain $domain --tag "exp_$name" $resume \
    --log-level warn >> "$dir/launch.log" 2>&1 &
  LAUNCH_PID=$!
  local tick=0
  while kill -0 "$LAUNCH_PID" 2>/dev/null; do
    sleep 1
    tick=$((tick + 1))
    if (( tick % 30 == 0 )) && kill -0 "$LAUNCH_PID" 2>/dev/null && [[ -s "$dir/metrics.csv" ]]; then
      say "  $name: iteration $(tail -n 1 "$dir/metrics.csv" | cut -d, -f1)/$k ($(( $(date +%s) - s0 )) s)"
    fi
  done
  if ! wait "$LAUNCH_PID"; then
    LAUNCH_PID=""
    echo "experiments.sh: training $name failed: see $dir/launch.log and $dir/logs/" >&2; exit 1
  fi
  LAUNCH_PID=""
  cp "$dir/checkpoint.bin" "$dir/snapshots/iter_$k.bin.tmp"
  mv "$dir/snapshots/iter_$k.bin.tmp" "$dir/snapshots/iter_$k.bin"
  echo "$k $(( $(date +%s) - s0 ))" >> "$dir/train_times.txt"
  say "  $name: iteration $k reached in $(( $(date +%s) - s0 )) s"
}

# evaluate OUTDIR CONFIG [truav-eval flags...]: EPISODES episodes, initial states of --seed 0.
N_EVAL=0
evaluate() {
  local dir=$1 config=$2; shift 2
  N_EVAL=$((N_EVAL + 1))
  if [[ -s "$dir/finals.csv" && -s "$dir/summary.json" ]]; then return 0; fi
  mkdir -p "$dir"
  "$EVAL" --config "$config" --episodes $EPISODES --seed 0 --csv-episodes $EPISODES \
    --out "$dir" --force --log-level warn "$@" > "$OUT/logs/eval.log" 2>&1 || {
    echo "experiments.sh: evaluation failed: $EVAL --config $config $* --out $dir (see $OUT/logs/eval.log)" >&2; exit 1; }
  "$PY" "$ROOT/deploy/exp_aggregate.py" "$dir" $KEEP
}

say "mode $([[ $QUICK == 1 ]] && echo quick || echo full): out $OUT; $ITERS iterations, seeds ${SEEDS[*]}, $EPISODES episodes"

# ---- Training (Fig. 5 and the policies of every other figure) ----
for m in "${METHODS[@]}"; do
  for s in "${SEEDS[@]}"; do
    train "${m}_s$s" "configs/compare/$m.pbtxt" $s $ITERS $ITERS ""
  done
done
# paper.pbtxt itself: capped at PAPER_ITERS; envs_per_actor = learn.num_envs (80) so one actor
# fills an iteration's batch (a dist setting, not a Table 3 hyperparameter).
train paper_s1 configs/paper.pbtxt 1 0 $PAPER_ITERS \
  "envs_per_actor: 80 keep_policy_every_iterations: ${PAPER_CKPTS[0]}"

# policy_at RUN K LAST: the policy RUN had at iteration K (LAST: its final iteration).
policy_at() {
  if [[ $2 == "$3" ]]; then echo "$OUT/train/$1/snapshots/iter_$2.bin"
  else echo "$OUT/train/$1/policies/policy-$(printf %07d "$2").bin"; fi
}

# ---- The trained controller: time to the success bar, every proposed seed ----
for s in "${SEEDS[@]}"; do
  say "eval criterion: proposed_s$s, every kept policy ($EPISODES episodes each)"
  "$PY" "$ROOT/deploy/criterion.py" "$OUT/train/proposed_s$s" --config configs/compare/proposed.pbtxt \
    --episodes $EPISODES --seed 0 > "$OUT/logs/criterion_s$s.log" 2>&1 || {
    echo "experiments.sh: deploy/criterion.py failed on proposed_s$s (see $OUT/logs/criterion_s$s.log)" >&2; exit 1; }
  tail -n 2 "$OUT/logs/criterion_s$s.log" | head -n 1
done

# ---- Fig. 6: behaviour at several checkpoints ----
say "eval fig6: proposed_s${SEEDS[0]} at iterations ${CKPTS[*]}; paper_s1 at ${PAPER_CKPTS[*]}"
for k in "${CKPTS[@]}"; do
  evaluate "$OUT/eval/checkpoints/iter_$k" configs/compare/proposed.pbtxt \
    --policy "$(policy_at "proposed_s${SEEDS[0]}" $k $ITERS)"
done
for k in "${PAPER_CKPTS[@]}"; do
  evaluate "$OUT/eval/paper_checkpoints/iter_$k" configs/paper.pbtxt \
    --policy "$(policy_at paper_s1 $k $PAPER_ITERS)"
done

# ---- Fig. 7, 8, 13-15: every method and seed, and the PID baseline, same initial states ----
say "eval fig7/8/13-15: ${METHODS[*]} x seeds ${SEEDS[*]} and PID"
for m in "${METHODS[@]}"; do
  for s in "${SEEDS[@]}"; do
    evaluate "$OUT/eval/methods/${m}_s$s" "configs/compare/$m.pbtxt" \
      --policy "$OUT/train/${m}_s$s/snapshots/iter_$ITERS.bin"
  done
done
evaluate "$OUT/eval/methods/pid" configs/compare/proposed.pbtxt --controller pid

# ---- Fig. 9-12: adaptability of the trained proposed policies, no retraining ----
for s in "${SEEDS[@]}"; do
  pol="$OUT/train/proposed_s$s/snapshots/iter_$ITERS.bin"
  say "eval fig9: proposed_s$s, mass x ${MASS[*]}"
  for x in "${MASS[@]}"; do
    evaluate "$OUT/eval/mass/s$s/m$x" configs/compare/proposed.pbtxt --policy "$pol" --mass-scale $x
  done
  say "eval fig10-11: proposed_s$s, wheelbase x ${WHEEL[*]}"
  for x in "${WHEEL[@]}"; do
    evaluate "$OUT/eval/wheelbase/s$s/w$x" configs/compare/proposed.pbtxt --policy "$pol" --wheelbase-scale $x
  done
  say "eval fig12: proposed_s$s, tilt schedules ${SCHEDULES[*]}"
  for x in "${SCHEDULES[@]}"; do
    evaluate "$OUT/eval/tilt/s$s/$x" configs/compare/proposed.pbtxt --policy "$pol" --tilt-schedule $x
  done
done

# ---- Robustness: the robust controller against the others, every case swept ----
if [[ $QUICK == 1 ]]; then ROBUST_ITERS=$ITERS; else ROBUST_ITERS=$(config_int configs/robust.pbtxt max_iterations); fi
for s in "${SEEDS[@]}"; do
  train "robust_s$s" configs/robust.pbtxt "$s" 0 "$ROBUST_ITERS" ""
done
say "eval robustness: robust, default (truav), paper's (proposed), PID on every case and sweep"
"$PY" "$ROOT/deploy/robustness_sweep.py" "$OUT/robustness" --episodes "$EPISODES" --seed 0 \
  --controller robust="--policy $OUT/train/robust_s${SEEDS[0]}/snapshots/iter_$ROBUST_ITERS.bin" \
  --controller default="--policy $OUT/train/truav_s${SEEDS[0]}/snapshots/iter_$ITERS.bin" \
  --controller paper="--policy $OUT/train/proposed_s${SEEDS[0]}/snapshots/iter_$ITERS.bin" \
  --controller pid="--controller pid" > "$OUT/logs/robustness.log" || {
  echo "experiments.sh: deploy/robustness_sweep.py failed (its message is above)" >&2; exit 1; }
# The other robust seeds on the table's cases, so that its numbers are not one seed's.
for s in "${SEEDS[@]:1}"; do
  "$ROOT/deploy/robustness.sh" "$OUT/robustness/robust_s$s" --policy \
    "$OUT/train/robust_s$s/snapshots/iter_$ROBUST_ITERS.bin" > "$OUT/logs/robustness_s$s.log" 2>&1 || {
    echo "experiments.sh: deploy/robustness.sh failed on robust_s$s (see $OUT/logs/robustness_s$s.log)" >&2; exit 1; }
done

say "$N_EVAL evaluations done; writing plots and report"
"$PY" "$ROOT/deploy/report.py" "$OUT"
# The robustness section, its plots referred to from report.md's folder.
{
  echo
  sed 's|(plots/sweep_|(robustness/plots/sweep_|' "$OUT/robustness/robustness.md"
  for s in "${SEEDS[@]:1}"; do
    echo
    echo "Robust controller, seed $s, on the same cases (deploy/robustness.sh):"
    echo
    cat "$OUT/robustness/robust_s$s/table.md"
  done
} >> "$OUT/report.md"
say "done: $OUT/report.md"
