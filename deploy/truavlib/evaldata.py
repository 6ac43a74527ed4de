"""Reading what the C++ programs write: truav-eval's output directories (summary.json,
finals.csv, steps_agg.csv) and the learner's metrics.csv. Every problem is a DataError naming the
file and what is wrong with it."""
import csv
import json
import os

import numpy as np

from . import stats


class DataError(Exception):
    pass


def read_json(path):
    if not os.path.isfile(path):
        raise DataError(f"{path}: missing (did experiments.sh finish this run?)")
    try:
        with open(path) as f:
            return json.load(f)
    except (ValueError, OSError) as e:
        raise DataError(f"{path}: not valid JSON: {e}") from None


def read_table(path, need=(), text=()):
    """A CSV file with a header -> column name -> numpy array: float, except the columns named in
    `text`, which stay strings. The columns in `need` must be present."""
    if not os.path.isfile(path):
        raise DataError(f"{path}: missing (did experiments.sh finish this run?)")
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f) if r]
    if len(rows) < 2:
        raise DataError(f"{path}: no data rows")
    header = rows[0]
    for c in need:
        if c not in header:
            raise DataError(f"{path}: column {c!r} missing")
    out = {}
    for i, c in enumerate(header):
        cells = []
        for n, r in enumerate(rows[1:], start=2):
            if len(r) != len(header):
                raise DataError(f"{path}:{n}: {len(r)} cells, the header has {len(header)}")
            cells.append(r[i])
        if c in text:
            out[c] = np.array(cells, dtype=object)
            continue
        try:
            out[c] = np.array([float(x) for x in cells], dtype=float)
        except ValueError as e:
            raise DataError(f"{path}: column {c!r}: non-numeric value ({e})") from None
    return out


METRICS_NEED = ("iteration", "return_mean", "episode_length_mean", "survival_rate")


def read_metrics(path, need=METRICS_NEED):
    """A learner metrics.csv, the last row of every iteration kept (a resumed learner may have
    repeated the iterations after its last checkpoint), in iteration order. survival_rate (the
    share of the iteration's episodes that survived) is read under its old name, success_rate,
    from a file written before it was renamed."""
    t = read_table(path, [c for c in need if c != "survival_rate"])
    if "survival_rate" not in t and "success_rate" in t:
        t["survival_rate"] = t.pop("success_rate")
    if "survival_rate" in need and "survival_rate" not in t:
        raise DataError(f"{path}: column 'survival_rate' missing")
    idx = np.array(stats.keep_last_per_iteration(t["iteration"]), dtype=int)
    return {k: v[idx] for k, v in t.items()}


class Eval:
    """One truav-eval output directory."""

    SUMMARY_NEED = ("success_rate", "final_roll_deg", "final_pitch_deg", "final_yaw_deg")
    FINALS_NEED = ("steps", "survived", "roll_deg", "pitch_deg", "yaw_deg", "vx_m_s", "y_m", "z_m",
                   "throttle_mean", "throttle_jitter")

    def __init__(self, d):
        self.dir = d
        self.s = read_json(os.path.join(d, "summary.json"))
        for k in self.SUMMARY_NEED:
            if k not in self.s:
                raise DataError(f"{os.path.join(d, 'summary.json')}: field {k!r} missing")
        self.agg = read_table(os.path.join(d, "steps_agg.csv"), ["step", "n", "thr1_mean"])
        self.fin = read_table(os.path.join(d, "finals.csv"), self.FINALS_NEED, text=("failure",))

    @property
    def success(self):
        return float(self.s["success_rate"])

    @property
    def survival(self):  # share of the episodes that reach the last step
        return float(self.fin["survived"].mean())

    def abs_final(self, k):  # mean |final angle| in deg over all episodes
        return float(self.s[f"final_{k}_deg"]["mean_abs"])

    @property
    def att(self):  # attitude error: mean of the three mean |final Euler angle|
        return stats.mean([self.abs_final(k) for k in ("roll", "pitch", "yaw")])

    @property
    def energy(self):  # mean throttle (a+1)/2 over episodes' flown steps and motors
        return float(self.fin["throttle_mean"].mean())

    @property
    def jitter(self):  # mean |throttle change| per step
        return float(self.fin["throttle_jitter"].mean())

    def window(self, signal, first, last):
        """Mean over steps first..last of a per-step aggregate column (weighted by the episodes
        flying)."""
        if signal not in self.agg:
            raise DataError(f"{os.path.join(self.dir, 'steps_agg.csv')}: column {signal!r} missing")
        return stats.window_mean(self.agg["step"], self.agg["n"], self.agg[signal], first, last)

    def final(self, col):
        return float(self.fin[col].mean())


def _front_level(e):
    return (e.window("thr1_mean", 150, 200) + e.window("thr2_mean", 150, 200)) / 2


def _front_spread(e):
    return (e.window("thr1_std", 150, 200) + e.window("thr2_std", 150, 200)) / 2


def _rear_spread(e):
    return (e.window("thr3_std", 100, 150) + e.window("thr4_std", 100, 150)) / 2


def _rear_oscillation(e):
    return (e.window("dthr3_mean", 100, 150) + e.window("dthr4_mean", 100, 150)) / 2


# The per-evaluation measures claims are judged on: id -> (label, function of an Eval). The
# claims table (deploy/experiments/claims.py) names them by id.
METRICS = {
    "front_level_150_200": ("front level, steps 150-200", _front_level),
    "front_spread_150_200": ("front spread (std), steps 150-200", _front_spread),
    "rear_spread_100_150": ("rear spread (std), steps 100-150", _rear_spread),
    "rear_oscillation_100_150": ("rear oscillation |Δthr|, steps 100-150", _rear_oscillation),
    "jitter": ("all motors |Δthr| per step (whole episode)", lambda e: e.jitter),
    "attitude_error": ("attitude error (°)", lambda e: e.att),
    "abs_final_roll": ("|final roll| (°)", lambda e: e.abs_final("roll")),
    "abs_final_pitch": ("|final pitch| (°)", lambda e: e.abs_final("pitch")),
    "abs_final_yaw": ("|final yaw| (°)", lambda e: e.abs_final("yaw")),
    "energy": ("mean throttle", lambda e: e.energy),
    "survival": ("survival", lambda e: e.survival),
    "success": ("success", lambda e: e.success),
}
