#!/usr/bin/env bash
# truav's learner against the PyTorch peer (deploy/torch_ppo.py), on one machine, one after the
# other: truav-launch trains as deploy/run.sh does (learner + actors over DDS; it stops at the
# criterion on validation, dist.stop_at_criterion, or at the config's bounds), then the peer
# trains on truav.VectorEnv for the same wall time (the time truav-launch took), checking the
# same criterion on the same validation starts. Both final policies are evaluated on the same
# test starts (truav-eval's evaluation, seed 0, 1000 episodes). Writes <out>/head_to_head.json and
# <out>/head_to_head.md: per learner the test success, iterations, env steps, wall time, and the
# time to the criterion where it was met, and the ratio of those times.
# Usage: deploy/head_to_head.sh [out dir (default runs/head-to-head-<date>)] [extra truav-launch
#        flags]. TRUAV_CONFIG: the config (default configs/default.pbtxt); TRUAV_BUILD_DIR: the
#        build (default build/); TRUAV_PEER_THREADS: the peer's torch threads (default nproc);
#        TRUAV_PEER_TIME_FACTOR: the peer trains for this many times truav's wall time (default 1;
#        10 tells whether the peer meets the criterion within ten times truav's time).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$ROOT/deploy/setup.sh"
cd "$ROOT"
BUILD="${TRUAV_BUILD_DIR:-$ROOT/build}"
CONFIG="${TRUAV_CONFIG:-configs/default.pbtxt}"
OUT="${1:-$ROOT/runs/head-to-head-$(date +%Y%m%d-%H%M%S)}"
shift || true
if [[ -e "$OUT" ]]; then
  echo "[head-to-head] $OUT exists: pick another directory" >&2
  exit 2
fi
if [[ ! -f "$BUILD/python/truav/__init__.py" ]]; then
  echo "[head-to-head] the Python module is not built in $BUILD/python (pybind11-dev missing?)" >&2
  exit 2
fi
FACTOR="${TRUAV_PEER_TIME_FACTOR:-1}"
if ! /usr/bin/python3 -c "import math, sys; f = float(sys.argv[1]); sys.exit(not (math.isfinite(f) and f > 0))" "$FACTOR" 2>/dev/null; then
  echo "[head-to-head] TRUAV_PEER_TIME_FACTOR=$FACTOR: must be a finite number > 0" >&2
  exit 2
fi
mkdir -p "$OUT"
export PYTHONPATH="$BUILD/python:$ROOT/deploy${PYTHONPATH:+:$PYTHONPATH}"

echo "[head-to-head] truav: training on $CONFIG into $OUT/truav"
t0=$(date +%s.%N)
"$BUILD/bin/truav-launch" --config "$CONFIG" --run-dir "$OUT/truav" "$@"
t1=$(date +%s.%N)
SECONDS_TRUAV=$(/usr/bin/python3 -c "print(f'{$t1 - $t0:.1f}')")
SECONDS_PEER=$(/usr/bin/python3 -c "print(f'{$FACTOR * $SECONDS_TRUAV:.1f}')")
# The policy the run ships: the validated one (policy.bin) where the run wrote it, else the last.
TRUAV_POLICY="$OUT/truav/policy.bin"
[[ -f "$TRUAV_POLICY" ]] || TRUAV_POLICY="$OUT/truav/checkpoint.bin"
"$BUILD/bin/truav-eval" --policy "$TRUAV_POLICY" --config "$CONFIG" \
  --episodes 1000 --seed 0 --csv-episodes 0 --out "$OUT/truav/eval" --log-level warn

echo "[head-to-head] PyTorch peer: training for ${SECONDS_PEER} s (${FACTOR}x truav's) into $OUT/peer"
/usr/bin/python3 -B -m torch_ppo --config "$CONFIG" --out "$OUT/peer" \
  --seconds "$SECONDS_PEER" --threads "${TRUAV_PEER_THREADS:-$(nproc)}" \
  --test-episodes 1000 --test-seed 0

/usr/bin/python3 - "$OUT" "$CONFIG" "$SECONDS_TRUAV" <<'EOF'
import csv, json, os, sys
out, config, launch_s = sys.argv[1], sys.argv[2], float(sys.argv[3])
load = lambda *p: json.load(open(os.path.join(out, *p)))
rows = list(csv.DictReader(open(os.path.join(out, "truav", "metrics.csv"))))
crit_path = os.path.join(out, "truav", "criterion.json")
crit = load("truav", "criterion.json") if os.path.exists(crit_path) else None
truav_eval = load("truav", "eval", "summary.json")
peer = load("peer", "result.json")
last = rows[-1]
truav = {"wall_time_s": launch_s, "iterations": int(last["iteration"]),
         "env_steps": int(last["env_steps"]), "test_success_rate": truav_eval["success_rate"],
         "criterion": ({"iteration": crit["iteration"], "wall_time_s": crit["training_time_s"],
                        "env_steps": crit["env_steps"]} if crit and crit["met"] else None)}
torch = {"wall_time_s": peer["wall_time_s"], "cpu_time_s": peer["cpu_time_s"], "iterations": peer["iterations"],
         "env_steps": peer["env_steps"], "test_success_rate": peer["test"]["success_rate"],
         "criterion": peer["criterion"]}
ratio = (torch["criterion"]["wall_time_s"] / truav["criterion"]["wall_time_s"]
         if truav["criterion"] and torch["criterion"] else None)
# Met by truav only: the peer's time is at least its whole run.
at_least = (torch["wall_time_s"] / truav["criterion"]["wall_time_s"]
            if truav["criterion"] and not torch["criterion"] else None)
result = {"config": config, "test": {"seed": 0, "episodes": 1000}, "truav": truav,
          "torch_ppo": torch, "time_to_criterion_ratio": ratio,
          "time_to_criterion_ratio_at_least": at_least}
json.dump(result, open(os.path.join(out, "head_to_head.json"), "w"), indent=2)
def when(c):
    return "not met" if c is None else f"{c['wall_time_s']:.0f} s (iteration {c['iteration']})"
lines = ["| learner | wall time | iterations | env steps | test success (seed 0, 1000) | time to criterion |",
         "|---|---|---|---|---|---|"]
for name, r in (("truav (truav-launch, DDS)", truav), ("PyTorch PPO peer", torch)):
    lines.append(f"| {name} | {r['wall_time_s']:.0f} s | {r['iterations']} | {r['env_steps']:,} | "
                 f"{100 * r['test_success_rate']:.1f} % | {when(r['criterion'])} |")
lines.append("")
if ratio is not None:
    lines.append(f"time to criterion, peer / truav: {ratio:.1f}x")
elif at_least is not None:
    lines.append(f"time to criterion, peer / truav: more than {at_least:.1f}x (the peer did not "
                 f"meet it in {torch['wall_time_s']:.0f} s)")
else:
    lines.append("time to criterion, peer / truav: not known (truav did not meet it)")
open(os.path.join(out, "head_to_head.md"), "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
EOF
echo "[head-to-head] results in $OUT/head_to_head.json and head_to_head.md"
