#!/usr/bin/env python3
"""Tabulates deploy/robustness.sh's summaries: one row per case, with its bar."""
import json
import pathlib
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the checkout
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from truavlib import stats  # noqa: E402

ORDER = ["nominal", "mass_0.7", "mass_1.3", "wheelbase_0.7", "wheelbase_1.5", "tilt_linear",
         "tilt_power", "tilt_sine", "tilt_quadratic", "turbulence_moderate", "sensor_noise",
         "motor_70"]


def main(out_dir):
    out = pathlib.Path(out_dir)
    print("| case | success | mean abs final roll / pitch / yaw (deg) | final speed (m/s) | bar |")
    print("|---|---|---|---|---|")
    met = 0
    rows = 0
    for name in ORDER:
        path = out / name / "summary.json"
        if not path.exists():
            print(f"| {name} | missing | | | |")
            continue
        s = json.loads(path.read_text())
        success = s["success_rate"]
        angles = [s[k]["mean_abs"]
                  for k in ("final_roll_deg", "final_pitch_deg", "final_yaw_deg")]
        speed = s["final_speed_m_s"]["mean"]
        need = stats.robustness_need(name)
        ok = stats.meets_robustness_bar(name, success, angles)
        met += ok
        rows += 1
        print(f"| {name} | {100 * success:.1f} % | "
              f"{angles[0]:.2f} / {angles[1]:.2f} / {angles[2]:.2f} | {speed:.2f} | "
              f"{'met' if ok else 'not met'} (>= {100 * need:.0f} %, < 3 deg) |")
    print(f"\n{met} of {rows} cases meet their bar.")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: robustness_table.py OUT_DIR")
    main(sys.argv[1])
