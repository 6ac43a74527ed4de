"""Measures the ceiling of every robustness case (truavlib/cases.py): the share of its starts that
can be flown at all, the bar the robust controller is held to (docs/robustness.md).

- A case without chance (ceiling_by "search": the nominal task, the airframe scales, the tilt
  schedules): truav-feasibility flies the given controller on the case's episodes and searches
  every start it fails, open loop over the whole throttle sequence from the controller's own; the
  ceiling is (starts flown + starts saved) / episodes. A start the search does not save within its
  iterations is not proven impossible, so this ceiling is a lower bound of the true one.
- A case with chance (ceiling_by "mpc": turbulence, sensor noise, a motor failing at a random
  time): truav-eval --controller mpc, which plans on the nominal model and knows no draw.

Usage (PYTHONPATH=deploy, as deploy/ceilings.sh runs it):
  python3 -m robustness_ceilings OUT_DIR --policy FILE [--seed N] [--episodes N] [--jobs N]
      [--case NAME]... [--build-dir DIR]
Writes OUT_DIR/<case>/search/ (feasibility.csv, sequences.csv) or OUT_DIR/<case>/mpc/ (truav-eval's
files), and OUT_DIR/ceilings.json, rewritten as each case finishes; resumable: a case in
ceilings.json is read back, not measured again.
"""
import argparse
import concurrent.futures
import csv
import json
import os
import pathlib
import subprocess
import sys
import time

from truavlib import tools
from truavlib.cases import CASES, MPC, SEARCH, bar_values

ROOT = pathlib.Path(__file__).resolve().parent.parent


class CeilingError(Exception):
    pass


def search_result(out, episodes):
    """The ceiling of a finished feasibility search in `out` over `episodes` starts."""
    with open(out / "feasibility.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    try:
        failed = [int(r["episode"]) for r in rows]
        saved = [int(r["episode"]) for r in rows if r["saved"] == "1"]
    except (KeyError, ValueError) as e:
        raise CeilingError(f"{out / 'feasibility.csv'}: not a truav-feasibility table ({e})")
    if len(failed) > episodes:
        raise CeilingError(f"{out / 'feasibility.csv'}: {len(failed)} searched starts of "
                           f"{episodes} episodes")
    unsaved = sorted(set(failed) - set(saved))
    return {"ceiling": (episodes - len(unsaved)) / episodes, "by": SEARCH,
            "controller_success": (episodes - len(failed)) / episodes,
            "searched": len(failed), "saved": len(saved), "unsaved": unsaved}


def mpc_result(out):
    success, angles = bar_values(json.loads((out / "summary.json").read_text()))
    return {"ceiling": success, "by": MPC, "angles_deg": angles}


def command(case, a, out):
    """The program run for `case` and the directory it writes."""
    config = str(ROOT / case.config)
    common = ["--config", config, "--seed", str(a.seed), "--episodes", str(a.episodes),
              "--force", "--log-level", "warn"] + list(case.flags)
    if case.ceiling_by == SEARCH:
        d = out / case.name / "search"
        return [tools.find_tool(a.build_dir, "truav-feasibility"), "--policy", a.policy,
                "--out", str(d)] + common, d
    if case.ceiling_by == MPC:
        d = out / case.name / "mpc"
        return [tools.find_tool(a.build_dir, "truav-eval"), "--controller", "mpc",
                "--csv-episodes", "0", "--out", str(d)] + common, d
    raise CeilingError(f"case {case.name}: no way to measure a ceiling by {case.ceiling_by!r}")


def measure(case, a, out):
    cmd, d = command(case, a, out)
    start = time.monotonic()
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise CeilingError(f"case {case.name}: {' '.join(cmd)} failed ({r.returncode}): "
                           f"{r.stderr.strip()}")
    result = search_result(d, a.episodes) if case.ceiling_by == SEARCH else mpc_result(d)
    result["seconds"] = time.monotonic() - start
    return result


def write(out, a, results):
    doc = {"seed": a.seed, "episodes": a.episodes, "policy": os.path.abspath(a.policy),
           "cases": {c.name: results[c.name] for c in CASES if c.name in results}}
    tmp = out / "ceilings.json.tmp"
    tmp.write_text(json.dumps(doc, indent=1) + "\n")
    tmp.replace(out / "ceilings.json")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out")
    ap.add_argument("--policy", required=True,
                    help="the controller whose flights start the search (a policy or checkpoint)")
    ap.add_argument("--seed", type=int, default=0, help="the initial states' seed (default 0)")
    ap.add_argument("--episodes", type=int, default=1000, help="per case (default 1000)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1,
                    help="cases measured at once (default: one per core)")
    ap.add_argument("--case", action="append", default=[], metavar="NAME",
                    help="only this case (repeatable; default every case)")
    ap.add_argument("--build-dir", default=str(ROOT / "build"))
    a = ap.parse_args(argv)
    if a.episodes < 1 or a.jobs < 1 or a.seed < 0:
        ap.error(f"--episodes ({a.episodes}) and --jobs ({a.jobs}) must be >= 1 and --seed "
                 f"({a.seed}) >= 0")
    if not os.path.isfile(a.policy):
        ap.error(f"--policy {a.policy}: no such file")
    names = [c.name for c in CASES]
    for n in a.case:
        if n not in names:
            ap.error(f"--case {n}: no such case (cases: {', '.join(names)})")
    chosen = [c for c in CASES if not a.case or c.name in a.case]
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    try:
        results = {}
        if (out / "ceilings.json").exists():
            old = json.loads((out / "ceilings.json").read_text())
            if (old.get("seed"), old.get("episodes")) != (a.seed, a.episodes):
                raise CeilingError(f"{out / 'ceilings.json'}: seed {old.get('seed')} and "
                                   f"{old.get('episodes')} episodes, not {a.seed} and "
                                   f"{a.episodes}: give another OUT_DIR")
            results.update(old.get("cases", {}))
        todo = [c for c in chosen if c.name not in results]
        print(f"[ceilings] {len(chosen) - len(todo)} of {len(chosen)} cases measured before; "
              f"{len(todo)} to measure, {a.jobs} at a time", file=sys.stderr, flush=True)
        with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
            futures = {pool.submit(measure, c, a, out): c for c in todo}
            for i, f in enumerate(concurrent.futures.as_completed(futures), 1):
                c = futures[f]
                r = f.result()
                results[c.name] = r
                write(out, a, results)
                print(f"[ceilings] {i}/{len(todo)} {c.name}: ceiling {100 * r['ceiling']:.1f} % "
                      f"by {r['by']} in {r['seconds']:.0f} s", file=sys.stderr, flush=True)
        write(out, a, results)
    except (CeilingError, tools.ToolError, OSError, ValueError) as e:
        sys.exit(f"robustness_ceilings: {e}")
    for c in chosen:
        r = results[c.name]
        print(f"{c.name}: {100 * r['ceiling']:.1f} % ({r['by']})")


if __name__ == "__main__":
    main()
