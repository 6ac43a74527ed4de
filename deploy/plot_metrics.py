#!/usr/bin/env python3
"""Training curves of a truav run (the paper's Fig. 5): mean episode return and mean episode
length per iteration, plus the survival share and the learner's diagnostics, from metrics.csv.

Usage: deploy/plot_metrics.py RUN_DIR/metrics.csv OUT.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    path, out = sys.argv[1], sys.argv[2]
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"{path}: {e.strerror}")
    if not rows:
        sys.exit(f"{path}: no iterations yet")
    try:
        col = {k: [float(r[k]) for r in rows] for k in rows[0].keys()}
    except ValueError as e:
        sys.exit(f"{path}: not a truav metrics.csv ({e})")
    it = col["iteration"]
    panels = [
        ("return_mean", "mean episode return"),
        ("episode_length_mean", "mean episode length (steps)"),
        ("success_rate", "episodes surviving 200 steps"),
        ("approx_kl", "approx. KL of the update"),
        ("explained_variance", "explained variance of V"),
        ("env_steps_per_s", "env steps / s"),
    ]
    fig, axes = plt.subplots(3, 2, figsize=(11, 9), sharex=True)
    for ax, (key, label) in zip(axes.flat, panels):
        ax.plot(it, col[key], lw=1.2)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("iteration")
    fig.suptitle(f"{path}: {len(rows)} iterations, {int(col['env_steps'][-1]):,} env steps, "
                 f"{col['wall_time_s'][-1]:.0f} s")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
