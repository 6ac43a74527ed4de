"""Robustness sweeps: several controllers on every robustness case, each case swept to where it
breaks (docs/robustness.md). The cases and their bar: truavlib/cases.py; each case is marked on the
sweep that passes through it.

Usage (PYTHONPATH=deploy, as deploy/experiments.sh runs it):
  python3 -m robustness_sweep OUT_DIR --controller NAME=ARGS [--controller NAME=ARGS ...]
                              [--episodes N] [--seed S] [--build-dir DIR]
  ARGS are truav-eval's controller flags, e.g. robust="--policy runs/robust-s1/checkpoint.bin"
  or pid="--controller pid".

Writes OUT_DIR/sweeps.csv (one row per sweep point and controller), OUT_DIR/plots/sweep_*.png
(success and the worst mean |final angle| against the swept value, one line per controller),
OUT_DIR/robustness.md (the table of every controller on every case with its bar, and where each
sweep breaks) and OUT_DIR/eval/... (each truav-eval run). Finished evaluations are skipped when
rerun.
"""
import argparse
import csv
import json
import pathlib
import shlex
import subprocess
import sys

from truavlib import tools
from truavlib.cases import (CASE_MIN_SUCCESS, CASES, MAX_MEAN_ABS_ANGLE_DEG, TILT_SCHEDULES,
                            bar_text, bar_values)

ROOT = pathlib.Path(__file__).resolve().parent.parent
EVAL = None  # truav-eval of --build-dir, set by main()
NOMINAL = ROOT / "configs" / "cases" / "nominal.pbtxt"

# The sensor levels the sweep scales: those of the sensor-noise case's config, read with
# truav-config by main() (field -> value).
SENSOR_FIELDS = ["position_noise_m", "position_bias_m", "velocity_noise_m_s", "velocity_bias_m_s",
                 "attitude_noise_rad", "attitude_bias_rad", "rate_noise_rad_s", "rate_bias_rad_s"]
SENSOR = {}


def sensor_levels(build_dir):
    """The sensor levels of the robustness case on the sensors sweep at x1."""
    case = next(c for c in CASES if c.sweep == "sensors" and c.value == 1)
    config = str(ROOT / case.config)
    values = tools.config_get(build_dir, config,
                              ["sim.disturbances.sensor_noise." + f for f in SENSOR_FIELDS])
    return {f: float(v) for f, v in zip(SENSOR_FIELDS, values)}


def turbulence(w20):
    return ("turbulence { intensity: TURBULENCE_BY_WIND_SPEED wind_speed_at_6m_m_s: %g }" % w20)


def sensors(scale):
    fields = " ".join("%s: %g" % (k, v * scale) for k, v in SENSOR.items())
    return "sensor_noise { %s delay_steps: %d }" % (fields, 1 if scale > 0 else 0)


def motor(eff):
    return ("actuators { thrust_scatter: 0 time_constant_scatter: 0 failure_probability: 1 "
            "failure_efficiency_min: %g failure_efficiency_max: %g throttle_levels: 0 }"
            % (eff, eff))


# name, label, values, and how a value becomes truav-eval flags or a disturbances section.
SWEEPS = [
    ("mass", "take-off mass scale", [0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5],
     lambda v: (["--mass-scale", str(v)], None)),
    ("wheelbase", "wheelbase scale", [0.4, 0.5, 0.7, 1.0, 1.3, 1.5, 1.8, 2.0],
     lambda v: (["--wheelbase-scale", str(v)], None)),
    ("tilt", "tilt schedule (Eq. 12)", TILT_SCHEDULES, lambda v: (["--tilt-schedule", v], None)),
    ("turbulence", "Dryden W20 (m/s); moderate = 15.4", [0, 2.5, 5, 7.7, 10, 15.4, 20, 23.1],
     lambda v: ([], turbulence(v))),
    ("sensors", "sensor noise and bias x the typical levels", [0, 0.5, 1, 2, 3, 4],
     lambda v: ([], sensors(v))),
    ("motor", "one motor's efficiency", [1.0, 0.9, 0.8, 0.7, 0.6, 0.5, 0.4],
     lambda v: ([], motor(v))),
]


def bar_cases():
    """(case, sweep, value) of every robustness case, in the cases' order; each case must be a
    point of its sweep."""
    values = {s[0]: s[2] for s in SWEEPS}
    out = []
    for c in CASES:
        if c.value not in values.get(c.sweep, []):
            raise ValueError(f"robustness case {c.name}: {c.sweep} = {c.value} is not a point of "
                             "the sweeps")
        out.append((c, c.sweep, c.value))
    return out


def run_point(out, sweep, value, name, args, episodes, seed):
    """truav-eval at one sweep point; returns its summary."""
    point = out / "eval" / sweep / str(value) / name
    summary = point / "summary.json"
    if summary.exists():
        return json.loads(summary.read_text())
    flags, section = dict((s[0], s[3]) for s in SWEEPS)[sweep](value)
    config = NOMINAL
    if section is not None:
        config = out / "configs" / ("%s_%s.pbtxt" % (sweep, value))
        config.parent.mkdir(parents=True, exist_ok=True)
        config.write_text('base: "%s"\nsim { disturbances { %s } }\n' % (NOMINAL, section))
    cmd = [str(EVAL)] + shlex.split(args) + ["--config", str(config), "--episodes",
                                             str(episodes), "--seed", str(seed), "--out",
                                             str(point), "--force", "--log-level", "warn",
                                             "--csv-episodes", "0"] + flags
    result = subprocess.run(cmd, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit("robustness_sweep: %s failed (%d): %s" % (" ".join(cmd), result.returncode,
                                                           result.stderr.strip()))
    return json.loads(summary.read_text())


def row(summary):
    return (*bar_values(summary), summary["final_speed_m_s"]["mean"])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out")
    ap.add_argument("--controller", action="append", required=True, metavar="NAME=ARGS")
    ap.add_argument("--episodes", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--build-dir", default=str(ROOT / "build"),
                    help="build directory to find truav-eval in (default: build/)")
    a = ap.parse_args()
    if a.episodes < 1:
        sys.exit("robustness_sweep: --episodes %d: must be >= 1" % a.episodes)
    try:
        bar_cases()
    except ValueError as e:
        sys.exit("robustness_sweep: %s" % e)
    global EVAL
    try:
        EVAL = tools.find_tool(a.build_dir, "truav-eval")
        SENSOR.update(sensor_levels(a.build_dir))
    except tools.ToolError as e:
        sys.exit("robustness_sweep: %s" % e)
    controllers = []
    for spec in a.controller:
        name, sep, args = spec.partition("=")
        if not sep or not name or not args:
            sys.exit("robustness_sweep: --controller %r: expected NAME=ARGS" % spec)
        controllers.append((name, args))
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    total = sum(len(s[2]) for s in SWEEPS) * len(controllers)
    done = 0
    results = {}  # (sweep, value, controller) -> (success, angles, speed)
    for sweep, _, values, _ in SWEEPS:
        for value in values:
            for name, args in controllers:
                done += 1
                print("[sweep %d/%d] %s = %s, %s" % (done, total, sweep, value, name),
                      file=sys.stderr, flush=True)
                results[(sweep, value, name)] = row(
                    run_point(out, sweep, value, name, args, a.episodes, a.seed))
    with open(out / "sweeps.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["sweep", "value", "controller", "success", "final_roll_deg",
                    "final_pitch_deg", "final_yaw_deg", "final_speed_m_s"])
        for (sweep, value, name), (s, ang, v) in results.items():
            w.writerow([sweep, value, name, s] + ang + [v])
    plot(out, controllers, results)
    report(out, controllers, results, a.episodes, a.seed)


def plot(out, controllers, results):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    (out / "plots").mkdir(exist_ok=True)
    for sweep, label, values, _ in SWEEPS:
        fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9, 3.2))
        xs = list(range(len(values))) if isinstance(values[0], str) else values
        for name, _ in controllers:
            succ = [100 * results[(sweep, v, name)][0] for v in values]
            worst = [max(results[(sweep, v, name)][1]) for v in values]
            ax1.plot(xs, succ, marker="o", label=name)
            ax2.plot(xs, worst, marker="o", label=name)
        ax1.axhline(100 * CASE_MIN_SUCCESS, color="grey", ls="--", lw=0.8)
        ax2.axhline(MAX_MEAN_ABS_ANGLE_DEG, color="grey", ls="--", lw=0.8)
        ax1.set_ylabel("success (%)")
        ax2.set_ylabel("worst mean |final angle| (deg)")
        ax2.set_yscale("log")
        for ax in (ax1, ax2):
            ax.set_xlabel(label)
            if isinstance(values[0], str):
                ax.set_xticks(xs)
                ax.set_xticklabels(values)
            ax.grid(alpha=0.3)
        ax1.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(out / "plots" / ("sweep_%s.png" % sweep), dpi=80)
        plt.close(fig)


def report(out, controllers, results, episodes, seed):
    names = [n for n, _ in controllers]
    lines = ["## Robustness", "",
             "%d episodes per point from Table 2's random starts (truav-eval --seed %d). Bar of "
             "each case: %s. Cells: success, worst mean |final angle| (deg)."
             % (episodes, seed, bar_text()),
             "", "| case | " + " | ".join(names) + " |",
             "|---|" + "---|" * len(names)]
    for case, sweep, value in bar_cases():
        cells = []
        for n in names:
            s, ang, _ = results[(sweep, value, n)]
            ok = case.meets(s, ang)
            cells.append("%.1f %%, %.2f%s" % (100 * s, max(ang), "" if ok else " (not met)"))
        lines.append("| %s | %s |" % (case.label, " | ".join(cells)))
    lines += ["", "Where each sweep breaks (the swept values at which success is >= %g %%):"
              % (100 * CASE_MIN_SUCCESS), "",
              "| sweep | " + " | ".join(names) + " |", "|---|" + "---|" * len(names)]
    for sweep, label, values, _ in SWEEPS:
        cells = []
        for n in names:
            ok = [str(v) for v in values if results[(sweep, v, n)][0] >= CASE_MIN_SUCCESS]
            cells.append(", ".join(ok) if ok else "none")
        lines.append("| %s | %s |" % (label, " | ".join(cells)))
    lines += [""] + ["![%s](plots/sweep_%s.png)" % (s[1], s[0]) for s in SWEEPS]
    (out / "robustness.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
