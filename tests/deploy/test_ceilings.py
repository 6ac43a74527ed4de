"""deploy/robustness_ceilings.py (deploy/ceilings.sh): a case's ceiling from a feasibility table,
and the whole measurement through this build's truav-feasibility and truav-eval on a few episodes:
what it writes, that a rerun reads a finished case back, and what it refuses."""
import contextlib
import io
import json
import os
import pathlib
import tempfile
import unittest

import robustness_ceilings
from truavlib.cases import MPC, SEARCH

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("TRUAV_BUILD_DIR", os.path.join(ROOT, "build"))
POLICY = os.path.join(ROOT, "tests", "data", "policy.bin")

HEADER = ("episode,initial_success,saved,iterations,rollouts,seconds,crashed,steps,roll_deg,"
          "pitch_deg,yaw_deg,vx_m_s,y_m,z_m,attitude_margin_deg,altitude_margin_m,"
          "lateral_margin_m,speed_margin_m_s,worst_fraction\n")


def run(argv):
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        robustness_ceilings.main(argv)
    return err.getvalue()


class SearchResultTest(unittest.TestCase):
    def test_flown_and_saved_starts_count_and_unsaved_ones_are_named(self):
        with tempfile.TemporaryDirectory() as d:
            d = pathlib.Path(d)
            rows = ["4,0,1,7,1800,0.2,0,200,1,1,1,10,0,5,4,1,1,1,0.8",
                    "9,0,0,100,25601,5.0,1,120,20,30,4,6,0,2,-25,-2,1,-2,3",
                    "2,0,1,3,700,0.1,0,200,1,1,1,10,0,5,4,1,1,1,0.9"]
            (d / "feasibility.csv").write_text(HEADER + "\n".join(rows) + "\n")
            r = robustness_ceilings.search_result(d, 10)
        self.assertEqual(r["by"], SEARCH)
        self.assertAlmostEqual(r["ceiling"], 0.9)
        self.assertAlmostEqual(r["controller_success"], 0.7)
        self.assertEqual((r["searched"], r["saved"], r["unsaved"]), (3, 2, [9]))

    def test_more_searched_starts_than_episodes_is_refused(self):
        with tempfile.TemporaryDirectory() as d:
            d = pathlib.Path(d)
            (d / "feasibility.csv").write_text(HEADER + "1,0,1\n2,0,1\n")
            with self.assertRaisesRegex(robustness_ceilings.CeilingError, "2 searched starts of 1"):
                robustness_ceilings.search_result(d, 1)


class MeasureTest(unittest.TestCase):
    def test_a_search_case_and_an_mpc_case_through_the_programs(self):
        with tempfile.TemporaryDirectory() as out:
            argv = [out, "--policy", POLICY, "--episodes", "2", "--seed", "3", "--case",
                    "mass_1.3", "--case", "sensor_noise", "--build-dir", BUILD]
            log = run(argv)
            self.assertIn("0 of 2 cases measured before; 2 to measure", log)
            doc = json.loads(pathlib.Path(out, "ceilings.json").read_text())
            self.assertEqual((doc["seed"], doc["episodes"]), (3, 2))
            self.assertEqual(list(doc["cases"]), ["mass_1.3", "sensor_noise"])
            mass, sensors = doc["cases"]["mass_1.3"], doc["cases"]["sensor_noise"]
            # The policy flies no start at x1.3 with the motors unchanged: both are searched.
            self.assertEqual((mass["by"], mass["controller_success"], mass["searched"]),
                             (SEARCH, 0.0, 2))
            self.assertAlmostEqual(mass["ceiling"], 1 - len(mass["unsaved"]) / 2)
            self.assertTrue(pathlib.Path(out, "mass_1.3", "search", "feasibility.csv").is_file())
            summary = json.loads(pathlib.Path(out, "sensor_noise", "mpc",
                                              "summary.json").read_text())
            self.assertEqual((sensors["by"], sensors["ceiling"]), (MPC, summary["success_rate"]))
            self.assertEqual((summary["controller"], summary["episodes"], summary["seed"]),
                             ("mpc", 2, "3"))  # a uint64 in JSON is a string
            # A rerun reads both back.
            self.assertIn("2 of 2 cases measured before; 0 to measure", run(argv))
            # Another episode count in the same directory is refused, naming it.
            with self.assertRaises(SystemExit) as e:
                run(argv[:4] + ["3"] + argv[5:])
            self.assertRegex(str(e.exception), "seed 3 and 2 episodes, not 3 and 3")

    def test_an_unknown_case_and_a_missing_policy_are_refused(self):
        with tempfile.TemporaryDirectory() as out:
            for argv, message in (([out, "--policy", POLICY, "--case", "mass_9"], "no such case"),
                                  ([out, "--policy", os.path.join(out, "none.bin")],
                                   "no such file")):
                err = io.StringIO()
                with contextlib.redirect_stderr(err), self.assertRaises(SystemExit):
                    robustness_ceilings.main(argv)
                self.assertIn(message, err.getvalue())


if __name__ == "__main__":
    unittest.main()
