#!/usr/bin/env python3
"""Training curves of a truav run (the paper's Fig. 5): mean episode return and mean episode
length per iteration, plus the survival share and the learner's diagnostics, from metrics.csv;
and, when validation.csv lies beside it (dist.stop_at_criterion), the learner's checks of its
policy against the success criterion.

Usage: deploy/plot_metrics.py RUN_DIR/metrics.csv OUT.png
"""
import csv
import os
import sys

import matplotlib
from matplotlib import pyplot as plt

matplotlib.use("Agg")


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
        ("survival_rate", "training episodes that survive"),
        ("approx_kl", "approx. KL of the update"),
        ("explained_variance", "explained variance of V"),
        ("env_steps_per_s", "env steps / s"),
    ]
    vpath = os.path.join(os.path.dirname(path), "validation.csv")
    val = []
    if os.path.exists(vpath):
        with open(vpath, newline="") as f:
            try:
                val = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
            except ValueError as e:
                sys.exit(f"{vpath}: not a truav validation.csv ({e})")
    rows_n = 4 if val else 3
    fig, axes = plt.subplots(rows_n, 2, figsize=(11, 3 * rows_n), sharex=True)
    if val:
        vit = [r["iteration"] for r in val]
        full = [r for r in val if not r["gave_up_early"]]
        ax = axes[3][0]
        ax.plot(vit, [100 * r["success_rate"] for r in val], lw=1, color="0.6",
                label="all checks (a check gives up once the bar is out of reach)")
        ax.plot([r["iteration"] for r in full], [100 * r["success_rate"] for r in full], "o",
                ms=3, label="complete checks")
        ax.set_ylabel("validation success (%)")
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
        ax = axes[3][1]
        for key, name in (("roll", "|roll|"), ("pitch", "|pitch|"), ("yaw", "|yaw|")):
            ax.plot(vit, [r[f"mean_abs_final_{key}_deg"] for r in val], lw=1, label=name)
        ax.set_ylabel("validation mean final angle (deg)")
        ax.set_ylim(0, 5)
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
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
