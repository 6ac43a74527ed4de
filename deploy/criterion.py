"""Time to the success criterion of a training run.

Evaluates every policy a run kept (dist.keep_policy_every_iterations: <run>/policies/
policy-NNNNNNN.bin) and its final checkpoint with truav-eval over the same episodes, and finds the
first one that meets the success bar: at least --min-success of the episodes succeed under the
config's success criterion, and the mean absolute final roll, pitch and yaw are each below
--max-deg degrees (deploy/truavlib/stats.py). The training time of a policy is training_time_s in
metrics.csv at its iteration: the learner's wall time summed over every learner process of the
run (the learner carries it through its checkpoint when resumed).

The final checkpoint is taken to be at the last iteration of metrics.csv (true when the run ended
normally: the learner saves it at every stop).

Writes <run>/criterion/criterion.csv (one row per policy), criterion.png and criterion.json (the
answer), and prints progress. Evaluations already in <run>/criterion/ are reused, so a second call
only evaluates new policies.

Usage (PYTHONPATH=deploy, as deploy/experiments.sh runs it):
  python3 -m criterion RUN_DIR [--episodes 1000] [--seed 0] [--build-dir build] [--eval FILE]
"""
import argparse
import csv
import json
import os
import re
import subprocess
import sys

from truavlib import stats, tools

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def fail(msg):
    print(f"criterion.py: {msg}", file=sys.stderr)
    sys.exit(1)


def read_metrics(path):
    """iteration -> (training seconds, env_steps) from a learner metrics.csv: its training_time_s
    (over every learner process of the run). A resumed run appends to the same file and may
    repeat the iterations after its last checkpoint: the later row (the one the final policy
    descends from) wins."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail(f"{path}: cannot read ({e.strerror})")
    if rows and "training_time_s" not in rows[0]:
        fail(f"{path}: no training_time_s column (written by a learner that did not record the "
             "run's training time; retrain, or resume into a new run directory)")
    out = {}
    for n, r in enumerate(rows, start=2):
        try:
            it, total = int(r["iteration"]), float(r["training_time_s"])
            steps = int(float(r["env_steps"]))
        except (KeyError, TypeError, ValueError):
            fail(f"{path}:{n}: not a learner metrics row (needs iteration, training_time_s, "
                 "env_steps)")
        out[it] = (total, steps)
    if not out:
        fail(f"{path}: no iterations recorded")
    return out


def evaluate(args, policy, out_dir):
    summary = os.path.join(out_dir, "summary.json")
    if os.path.exists(summary):  # reuse an earlier evaluation only if it is of the same episodes
        try:
            with open(summary) as f:
                old = json.load(f)
            same = old.get("episodes") == args.episodes and int(old.get("seed", -1)) == args.seed
        except (OSError, ValueError):
            same = False
        if not same:
            os.remove(summary)
    if not os.path.exists(summary):
        cmd = [args.eval, "--policy", policy, "--config", args.config, "--episodes",
               str(args.episodes), "--seed", str(args.seed), "--out", out_dir, "--csv-episodes", "0",
               "--log-level", "warn", "--force"]
        r = subprocess.run(cmd)
        if r.returncode != 0:
            fail(f"truav-eval failed (exit {r.returncode}) on {policy}: {' '.join(cmd)}")
    try:
        with open(summary) as f:
            s = json.load(f)
        return {
            "success_rate": s["success_rate"],
            "roll": s["final_roll_deg"]["mean_abs"],
            "pitch": s["final_pitch_deg"]["mean_abs"],
            "yaw": s["final_yaw_deg"]["mean_abs"],
            "speed": s["final_speed_m_s"]["mean"],
        }
    except (OSError, ValueError, KeyError) as e:
        fail(f"{summary}: not a truav-eval summary ({e!r})")


def plot(rows, args, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    t = [r["training_time_s"] for r in rows]
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    a1.plot(t, [100 * r["success_rate"] for r in rows], "o-", ms=3)
    a1.axhline(100 * args.min_success, color="k", ls="--", lw=0.8, label="bar")
    a1.set_ylabel("success (%)")
    a1.set_ylim(max(0, min(100 * r["success_rate"] for r in rows) - 5), 100.5)
    a1.legend(loc="lower right")
    for k in ("roll", "pitch", "yaw"):
        a2.plot(t, [r[k] for r in rows], "o-", ms=3, label=f"|{k}|")
    a2.axhline(args.max_deg, color="k", ls="--", lw=0.8, label="bar")
    a2.set_ylabel("mean abs final angle (deg)")
    a2.set_ylim(0, max(3 * args.max_deg, 0.1))
    a2.set_xlabel("training time (s, learner, every process of the run)")
    a2.legend(loc="upper right", ncol=4)
    first = next((r for r in rows if r["meets"]), None)
    for a in (a1, a2):
        if first:
            a.axvline(first["training_time_s"], color="g", lw=1)
    fig.suptitle(f"{os.path.basename(os.path.abspath(args.run))}: {args.episodes} evaluation episodes "
                 f"per policy (seed {args.seed})"
                 + (f"; bar first met at {first['training_time_s']:.0f} s" if first else "; bar not met"))
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("run", help="run directory (metrics.csv, policies/, checkpoint.bin)")
    p.add_argument("--config", help="run config (default: RUN/config.pbtxt)")
    p.add_argument("--episodes", type=int, default=1000)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--min-success", type=float, default=stats.SUCCESS_BAR_MIN_SUCCESS)
    p.add_argument("--max-deg", type=float, default=stats.SUCCESS_BAR_MAX_DEG)
    p.add_argument("--build-dir", default=os.path.join(ROOT, "build"),
                   help="build directory to find truav-eval in (default: build/)")
    p.add_argument("--eval", help="truav-eval to run (default: the one in --build-dir)")
    args = p.parse_args()
    if args.episodes < 1:
        fail(f"--episodes {args.episodes}: must be >= 1")
    if not 0 < args.min_success <= 1:
        fail(f"--min-success {args.min_success}: must be in (0, 1]")
    if not args.max_deg > 0:
        fail(f"--max-deg {args.max_deg}: must be > 0")
    args.config = args.config or os.path.join(args.run, "config.pbtxt")
    if args.eval is None:
        try:
            args.eval = tools.find_tool(args.build_dir, "truav-eval")
        except tools.ToolError as e:
            fail(str(e))
    for f in (args.config, args.eval):
        if not os.path.exists(f):
            fail(f"{f}: no such file")
    metrics = read_metrics(os.path.join(args.run, "metrics.csv"))
    last = max(metrics)

    policies = {}
    pol_dir = os.path.join(args.run, "policies")
    if os.path.isdir(pol_dir):
        for name in os.listdir(pol_dir):
            m = re.fullmatch(r"policy-(\d+)\.bin", name)
            if m:
                policies[int(m.group(1))] = os.path.join(pol_dir, name)
    ckpt = os.path.join(args.run, "checkpoint.bin")
    if os.path.exists(ckpt) and last not in policies:
        policies[last] = ckpt
    if not policies:
        fail(f"{args.run}: no policies/policy-*.bin and no checkpoint.bin to evaluate")

    out_root = os.path.join(args.run, "criterion")
    os.makedirs(out_root, exist_ok=True)
    rows = []
    for n, it in enumerate(sorted(policies), start=1):
        if it not in metrics:
            fail(f"{policies[it]}: iteration {it} is not in {args.run}/metrics.csv")
        r = evaluate(args, policies[it], os.path.join(out_root, f"iter_{it:07d}"))
        r.update(iteration=it, training_time_s=metrics[it][0], env_steps=metrics[it][1])
        r["meets"] = stats.meets_success_bar(r["success_rate"], [r["roll"], r["pitch"], r["yaw"]],
                                             args.min_success, args.max_deg)
        rows.append(r)
        print(f"[criterion] {n}/{len(policies)} iteration {it} ({r['training_time_s']:.0f} s): success "
              f"{100 * r['success_rate']:.1f} %, |roll| {r['roll']:.2f} |pitch| {r['pitch']:.2f} "
              f"|yaw| {r['yaw']:.2f} deg{'  MEETS THE BAR' if r['meets'] else ''}", flush=True)

    cols = ["iteration", "training_time_s", "env_steps", "success_rate", "roll", "pitch", "yaw", "speed",
            "meets"]
    with open(os.path.join(out_root, "criterion.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols, extrasaction="ignore")
        w.writeheader()
        w.writerows([dict(r, meets=int(r["meets"])) for r in rows])
    first = next((r for r in rows if r["meets"]), None)
    final = rows[-1]
    answer = {
        "bar": {"min_success_rate": args.min_success, "max_mean_abs_final_angle_deg": args.max_deg,
                "episodes": args.episodes, "seed": args.seed},
        "first_meeting": first,
        "final": final,
        "time_to_criterion_s": first["training_time_s"] if first else None,
    }
    with open(os.path.join(out_root, "criterion.json"), "w") as f:
        json.dump(answer, f, indent=2)
    plot(rows, args, os.path.join(out_root, "criterion.png"))
    if first:
        print(f"[criterion] bar first met at iteration {first['iteration']}, "
              f"{first['training_time_s']:.0f} s of training; the final policy "
              f"{'meets' if final['meets'] else 'does NOT meet'} it")
    else:
        print("[criterion] no policy of this run meets the bar")
    print(f"[criterion] {out_root}/criterion.png, criterion.csv, criterion.json")


if __name__ == "__main__":
    main()
