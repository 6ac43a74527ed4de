#!/usr/bin/python3
"""Reduce one truav-eval output directory to the numbers the experiment plots need.

Usage: deploy/exp_aggregate.py EVAL_DIR [--keep-steps]

Reads EVAL_DIR/steps.csv (every episode's steps, written by truav-eval --csv-episodes N) and
writes, next to it:
  steps_agg.csv  per step (1..200): episodes still flying (n) and, for each signal, the mean,
                 standard deviation, 10th and 90th percentile over those episodes. Signals: world
                 forward speed vx (m/s), y and z (m), roll/pitch/yaw (deg), throttles thr1..thr4 =
                 (a_i + 1) / 2 in [0, 1], and the mean throttle thr_mean, and
                 dthr1..dthr4 = |thr_t - thr_(t-1)| (output jitter per step).
  finals.csv     per episode: steps flown, survived (reached the last step), the final state
                 (roll, pitch, yaw in deg, vx, y, z) and the episode's mean throttle and mean
                 absolute throttle change per step (jitter).
Then deletes steps.csv (about 50 MB per 1000 episodes) unless --keep-steps is given.
"""
import os
import sys

import numpy as np

SIGNALS = ["vx", "y", "z", "roll", "pitch", "yaw", "thr1", "thr2", "thr3", "thr4", "thr_mean",
           "dthr1", "dthr2", "dthr3", "dthr4"]


def fail(msg):
    sys.stderr.write(f"exp_aggregate.py: {msg}\n")
    sys.exit(1)


def main(argv):
    if len(argv) < 2:
        fail("usage: exp_aggregate.py EVAL_DIR [--keep-steps]")
    d = argv[1]
    keep = "--keep-steps" in argv[2:]
    path = os.path.join(d, "steps.csv")
    if not os.path.isfile(path):
        fail(f"{path}: missing (run truav-eval with --csv-episodes > 0)")
    with open(path) as f:
        header = f.readline().strip().split(",")
    need = ["episode", "step", "y_m", "z_m", "vx_w_m_s", "roll_rad", "pitch_rad", "yaw_rad",
            "a1", "a2", "a3", "a4"]
    missing = [c for c in need if c not in header]
    if missing:
        fail(f"{path}: columns {missing} missing from the header")
    try:
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    except ValueError as e:
        fail(f"{path}: cannot parse: {e}")
    if data.shape[0] == 0:
        fail(f"{path}: no rows")
    # truav-eval writes a batch's episodes step by step: sort the rows by (episode, step).
    data = data[np.lexsort((data[:, header.index("step")], data[:, header.index("episode")]))]
    col = {c: data[:, header.index(c)] for c in need}
    ep = col["episode"].astype(int)
    step = col["step"].astype(int)
    thr = [(col[f"a{i}"] + 1.0) / 2.0 for i in range(1, 5)]
    sig = {
        "vx": col["vx_w_m_s"], "y": col["y_m"], "z": col["z_m"],
        "roll": np.degrees(col["roll_rad"]), "pitch": np.degrees(col["pitch_rad"]),
        "yaw": np.degrees(col["yaw_rad"]),
        "thr1": thr[0], "thr2": thr[1], "thr3": thr[2], "thr4": thr[3],
        "thr_mean": (thr[0] + thr[1] + thr[2] + thr[3]) / 4.0,
    }
    # |thr_t - thr_{t-1}| within an episode (rows sorted by episode, step); 0 at step 1.
    same = np.r_[False, (ep[1:] == ep[:-1]) & (step[1:] == step[:-1] + 1)]
    for i in range(4):
        dd = np.zeros_like(thr[i])
        dd[1:] = np.abs(np.diff(thr[i]))
        sig[f"dthr{i + 1}"] = np.where(same, dd, 0.0)
    max_step = int(step.max())
    rows = []
    order = np.argsort(step, kind="stable")
    s_sorted = step[order]
    bounds = np.searchsorted(s_sorted, np.arange(1, max_step + 2))
    for s in range(1, max_step + 1):
        idx = order[bounds[s - 1]:bounds[s]]
        row = [s, len(idx)]
        for k in SIGNALS:
            v = sig[k][idx]
            if len(v):
                row += [v.mean(), v.std(), np.percentile(v, 10), np.percentile(v, 90)]
            else:
                row += [np.nan] * 4
        rows.append(row)
    hdr = ["step", "n"] + [f"{k}_{q}" for k in SIGNALS for q in ("mean", "std", "p10", "p90")]
    np.savetxt(os.path.join(d, "steps_agg.csv"), np.array(rows), delimiter=",",
               header=",".join(hdr), comments="", fmt="%.6g")

    # Per episode: the last row is the final state; jitter = mean |thr_t - thr_{t-1}|.
    order = np.lexsort((step, ep))
    e_sorted = ep[order]
    starts = np.flatnonzero(np.r_[True, e_sorted[1:] != e_sorted[:-1]])
    ends = np.r_[starts[1:], len(order)]
    fin = []
    T = np.stack(thr, axis=1)
    for a, b in zip(starts, ends):
        idx = order[a:b]
        last = idx[-1]
        t = T[idx]
        jit = np.abs(np.diff(t, axis=0)).mean() if len(idx) > 1 else 0.0
        fin.append([e_sorted[a], len(idx), 1 if step[last] >= max_step else 0,
                    sig["roll"][last], sig["pitch"][last], sig["yaw"][last],
                    sig["vx"][last], sig["y"][last], sig["z"][last], t.mean(), jit])
    np.savetxt(os.path.join(d, "finals.csv"), np.array(fin), delimiter=",",
               header="episode,steps,survived,roll_deg,pitch_deg,yaw_deg,vx_m_s,y_m,z_m,"
                      "throttle_mean,throttle_jitter", comments="", fmt="%.6g")
    if not keep:
        os.remove(path)


if __name__ == "__main__":
    main(sys.argv)
