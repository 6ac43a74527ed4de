"""The main job's verdict: does the trained controller of a run meet the success criterion on the
test set, and how long did training take to meet it on the validation set?

First lists the results the run directory holds (a run without a criterion, or without a
completed check, has no policy.bin; one without a check no criterion.json). Reads
RUN/criterion.json (written by the learner, dist.stop_at_criterion) and RUN/eval/summary.json
(truav-eval on the test seed, which judges the same criterion and writes its verdict there:
this script does not judge again). Prints the test result, then one last line with the verdict.
Exit 0 whether or not the criterion is met (and when the run had no criterion: no
criterion.json); 1 when a file is malformed or eval/summary.json is missing.

Usage (PYTHONPATH=deploy, as deploy/run.sh runs it): python3 -m verdict RUN_DIR
"""
import json
import os
import sys

from truavlib import stats


# What deploy/run.sh leaves in a run directory, in the order the last message lists them.
RESULT_FILES = ("metrics.csv", "validation.csv", "training.png", "checkpoint.bin", "policy.bin",
                "criterion.json", "logs/", "eval/summary.json", "eval/plot.png")


def results_line(run):
    """'[run] results in RUN: ...' naming only the result files that exist in RUN."""
    have = [f for f in RESULT_FILES if os.path.exists(os.path.join(run, f))]
    return f"[run] results in {run}: {', '.join(have) if have else 'none'}"


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except OSError as e:
        sys.exit(f"{path}: {e.strerror}")
    except json.JSONDecodeError as e:
        sys.exit(f"{path}: not JSON ({e})")


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    run = sys.argv[1]
    print(results_line(run))
    summary = load(os.path.join(run, "eval", "summary.json"))
    crit_path = os.path.join(run, "criterion.json")
    crit = load(crit_path) if os.path.exists(crit_path) else None
    try:
        angles = [summary[f"final_{k}_deg"]["mean_abs"] for k in ("roll", "pitch", "yaw")]
        speed = summary["final_speed_m_s"]["mean"]
        success = summary["success_rate"]
        episodes = summary["episodes"]
        seed = summary.get("seed", "0")
    except KeyError as e:
        sys.exit(f"{run}: criterion.json or eval/summary.json lacks {e}")
    z = summary.get("final_altitude_error_m", {}).get("mean_abs", 0.0)
    y = summary.get("final_lateral_error_m", {}).get("mean_abs", 0.0)
    print(f"[run] test (seed {seed}, {episodes} episodes): success {100 * success:.1f} %; mean "
          f"|final roll| {angles[0]:.2f}, |pitch| {angles[1]:.2f}, |yaw| {angles[2]:.2f} deg; "
          f"speed {speed:.2f} m/s; mean |z - 5| {z:.2f} m, |y| {y:.2f} m")
    if crit is None:
        print("[run] no success criterion to judge by: the run's config has "
              "dist.stop_at_criterion.every_iterations 0 (no criterion.json)")
        return
    try:
        test_ok, bar = stats.test_verdict(summary)
    except KeyError as e:
        sys.exit(f"{run}/eval/summary.json: no criterion verdict (lacks {e}): evaluate with the "
                 "run's config.pbtxt, whose dist section holds the criterion")
    # training_time_s: the learner time over every process of the run; a criterion.json written
    # before the learner recorded it has only this process's wall time.
    if "training_time_s" in crit:
        seconds, note = crit["training_time_s"], ""
    else:
        seconds = crit["wall_time_s"]
        note = " (a resumed run: this process's time)" if crit.get("resumed") else ""
    if crit.get("met"):
        when = (f"training met it on validation at iteration {crit['iteration']} after "
                f"{seconds:.0f} s{note} ({crit['env_steps']:,} env steps)")
    else:
        when = (f"training did NOT meet it on validation (last check at iteration "
                f"{crit['iteration']}, {seconds:.0f} s{note})")
        best = crit.get("best")
        if best:
            when += (f"; the policy tested is the best validated one, iteration "
                     f"{best['iteration']} ({100 * best['validation']['success_rate']:.1f} % of "
                     f"{best['validation']['episodes']} validation starts)")
    verdict = "MEETS" if test_ok else "does NOT meet"
    print(f"[run] the controller {verdict} the criterion ({bar}) on the test set; {when}")


if __name__ == "__main__":
    main()
