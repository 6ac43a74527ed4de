#!/usr/bin/python3
"""Plots a soak run (deploy/soak.sh): resident memory of every process over time, and the
learner's throughput per iteration.

Usage: plot_soak.py <soak.csv> <metrics.csv> <out.png>
"""
import csv
import sys

import matplotlib
from matplotlib import pyplot as plt

matplotlib.use("Agg")


def main(argv):
    if len(argv) != 4:
        sys.exit("usage: plot_soak.py <soak.csv> <metrics.csv> <out.png>")
    series = {}
    with open(argv[1], newline="") as f:
        for row in csv.DictReader(f):
            t, rss = float(row["t_s"]), float(row["rss_kb"]) / 1024
            series.setdefault(row["role"], ([], []))
            series[row["role"]][0].append(t / 60)
            series[row["role"]][1].append(rss)
    wall, rate = [], []
    with open(argv[2], newline="") as f:
        for row in csv.DictReader(f):
            wall.append(float(row["wall_time_s"]) / 60)
            rate.append(float(row["env_steps_per_s"]))
    fig, (a, b) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    for role in sorted(series):
        a.plot(*series[role], label=role, linewidth=1)
    a.axvline(2, color="grey", linestyle=":", linewidth=1)
    a.set_ylabel("resident memory (MB)")
    a.set_title("soak run: memory per process (dotted: end of warm-up)")
    a.legend(fontsize=7, ncol=4)
    b.plot(wall, rate, linewidth=0.8)
    b.set_xlabel("time (min)")
    b.set_ylabel("env steps / s (per iteration)")
    b.set_ylim(bottom=0)
    fig.tight_layout()
    fig.savefig(argv[3], dpi=110)


if __name__ == "__main__":
    main(sys.argv)
