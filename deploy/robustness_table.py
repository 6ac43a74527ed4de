"""Tabulates deploy/robustness.sh's summaries: one row per robustness case (truavlib/cases.py),
with its bar; given the cases' ceilings (deploy/ceilings.sh's ceilings.json), with each ceiling and
the bar held to it (Case.meets_ceiling_bar).

Usage (PYTHONPATH=deploy, as deploy/robustness.sh runs it):
  python3 -m robustness_table OUT_DIR [CEILINGS_JSON]
"""
import json
import pathlib
import sys

from truavlib.cases import CASES, MAX_MEAN_ABS_ANGLE_DEG, bar_values


def read_ceilings(path):
    """(seed, episodes, case name -> ceiling as a share) of a ceilings.json; ValueError naming
    the file otherwise."""
    try:
        doc = json.loads(pathlib.Path(path).read_text())
        return (int(doc["seed"]), int(doc["episodes"]),
                {name: float(c["ceiling"]) for name, c in doc["cases"].items()})
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise ValueError(f"{path}: not a ceilings.json of deploy/ceilings.sh ({e})") from None


def main(out_dir, ceilings_path=None):
    out = pathlib.Path(out_dir)
    ceilings = None
    if ceilings_path:
        ceiling_seed, ceiling_episodes, ceilings = read_ceilings(ceilings_path)
    if ceilings is None:
        print("| case | success | mean abs final roll / pitch / yaw (deg) | final speed (m/s) | bar |")
        print("|---|---|---|---|---|")
    else:
        print("| case | ceiling | success | mean abs final roll / pitch / yaw (deg) | final speed "
              "(m/s) | bar |")
        print("|---|---|---|---|---|---|")
    met = 0
    rows = 0
    for case in CASES:
        path = out / case.name / "summary.json"
        ceiling = None if ceilings is None else ceilings.get(case.name)
        first = f"| {case.name} |"
        if ceilings is not None:
            first += " missing |" if ceiling is None else f" {100 * ceiling:.1f} % |"
        if not path.exists():
            print(f"{first} missing | | | |")
            continue
        s = json.loads(path.read_text())
        if ceilings is not None and (int(s["seed"]), int(s["episodes"])) != (ceiling_seed,
                                                               ceiling_episodes):
            raise ValueError(f"{path}: seed {s['seed']} and {s['episodes']} episodes, but the "
                             f"ceilings {ceilings_path} are of seed {ceiling_seed} and "
                             f"{ceiling_episodes} episodes")
        success, angles = bar_values(s)
        speed = s["final_speed_m_s"]["mean"]
        if ceilings is None:
            ok = case.meets(success, angles)
            bar = f">= {100 * case.min_success:.0f} %, < {MAX_MEAN_ABS_ANGLE_DEG:g} deg"
        elif ceiling is None:
            ok, bar = False, "no ceiling"
        else:
            ok = case.meets_ceiling_bar(success, angles, ceiling)
            bar = case.ceiling_bar_text(ceiling)
        met += ok
        rows += 1
        print(f"{first} {100 * success:.1f} % | "
              f"{angles[0]:.2f} / {angles[1]:.2f} / {angles[2]:.2f} | {speed:.2f} | "
              f"{'met' if ok else 'not met'} ({bar}) |")
    print(f"\n{met} of {rows} cases meet their bar.")


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        sys.exit("usage: python3 -m robustness_table OUT_DIR [CEILINGS_JSON]")
    try:
        main(*sys.argv[1:])
    except ValueError as e:
        sys.exit(f"robustness_table: {e}")
