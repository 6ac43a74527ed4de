#!/usr/bin/python3
"""Plot a truav-eval steps.csv: speed, y, z, roll, pitch, yaw and the four throttles against the
control step, as the mean over episodes with a band of +- one standard deviation (and the min-max
range, lighter). Episodes that ended early contribute only to the steps they lived.

Usage: plot_eval.py STEPS_CSV OUT_PNG [--title TEXT]
Needs numpy and matplotlib (Debian: python3-matplotlib; use /usr/bin/python3).
"""
import argparse
import sys

import numpy as np
import matplotlib
from matplotlib import pyplot as plt

matplotlib.use("Agg")

PANELS = [
    ("vx_w_m_s", "forward speed vx (m/s)", 1.0),
    ("y_m", "y (m)", 1.0),
    ("z_m", "z (m)", 1.0),
    ("roll_rad", "roll (deg)", 180.0 / np.pi),
    ("pitch_rad", "pitch (deg, + nose down)", 180.0 / np.pi),
    ("yaw_rad", "yaw (deg)", 180.0 / np.pi),
    ("a1", "throttle a1 (front left)", 1.0),
    ("a2", "throttle a2 (front right)", 1.0),
    ("a3", "throttle a3 (rear right)", 1.0),
    ("a4", "throttle a4 (rear left)", 1.0),
]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv")
    ap.add_argument("png")
    ap.add_argument("--title", default="")
    args = ap.parse_args()
    try:
        d = np.genfromtxt(args.csv, delimiter=",", names=True)
    except OSError as e:
        sys.exit(f"plot_eval.py: {args.csv}: {e}")
    d = np.atleast_1d(d)
    missing = [c for c, _, _ in PANELS + [("episode", "", 1), ("step", "", 1)]
               if c not in (d.dtype.names or ())]
    if d.size == 0 or missing:
        sys.exit(f"plot_eval.py: {args.csv}: no rows or missing columns {missing}")
    steps = d["step"].astype(int)
    n_steps = steps.max()
    episodes = np.unique(d["episode"])
    fig, axes = plt.subplots(5, 2, figsize=(12, 14), sharex=True)
    for ax, (col, label, scale) in zip(axes.flat, PANELS):
        grid = np.full((len(episodes), n_steps), np.nan)
        ep_index = np.searchsorted(episodes, d["episode"])
        grid[ep_index, steps - 1] = d[col] * scale
        x = np.arange(1, n_steps + 1)
        alive = ~np.all(np.isnan(grid), axis=0)
        mean = np.nanmean(grid[:, alive], axis=0)
        std = np.nanstd(grid[:, alive], axis=0)
        lo, hi = np.nanmin(grid[:, alive], axis=0), np.nanmax(grid[:, alive], axis=0)
        ax.fill_between(x[alive], lo, hi, color="C0", alpha=0.12, lw=0)
        ax.fill_between(x[alive], mean - std, mean + std, color="C0", alpha=0.3, lw=0)
        ax.plot(x[alive], mean, color="C0", lw=1.5)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("control step (0.02 s)")
    title = args.title or f"{args.csv}: {len(episodes)} episodes (mean, +-1 std, min-max)"
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(args.png, dpi=110)
    print(f"wrote {args.png}")


if __name__ == "__main__":
    main()
