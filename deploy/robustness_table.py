"""Tabulates deploy/robustness.sh's summaries: one row per robustness case (truavlib/cases.py),
with its bar.

Usage (PYTHONPATH=deploy, as deploy/robustness.sh runs it): python3 -m robustness_table OUT_DIR
"""
import json
import pathlib
import sys

from truavlib.cases import CASES, MAX_MEAN_ABS_ANGLE_DEG


def main(out_dir):
    out = pathlib.Path(out_dir)
    print("| case | success | mean abs final roll / pitch / yaw (deg) | final speed (m/s) | bar |")
    print("|---|---|---|---|---|")
    met = 0
    rows = 0
    for case in CASES:
        path = out / case.name / "summary.json"
        if not path.exists():
            print(f"| {case.name} | missing | | | |")
            continue
        s = json.loads(path.read_text())
        success = s["success_rate"]
        angles = [s[k]["mean_abs"]
                  for k in ("final_roll_deg", "final_pitch_deg", "final_yaw_deg")]
        speed = s["final_speed_m_s"]["mean"]
        ok = case.meets(success, angles)
        met += ok
        rows += 1
        print(f"| {case.name} | {100 * success:.1f} % | "
              f"{angles[0]:.2f} / {angles[1]:.2f} / {angles[2]:.2f} | {speed:.2f} | "
              f"{'met' if ok else 'not met'} (>= {100 * case.min_success:.0f} %, "
              f"< {MAX_MEAN_ABS_ANGLE_DEG:g} deg) |")
    print(f"\n{met} of {rows} cases meet their bar.")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: python3 -m robustness_table OUT_DIR")
    main(sys.argv[1])
