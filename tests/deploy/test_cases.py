"""The robustness cases (deploy/truavlib/cases.py), the one list that deploy/robustness.sh,
robustness_table.py and robustness_sweep.py read: its bar, the lines the shell script reads, the
table written from it, and the sweep points it marks."""
import contextlib
import io
import json
import os
import subprocess
import sys
import tempfile
import unittest

import robustness_sweep
import robustness_table
from truavlib import cases
from truavlib.cases import CASES

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("TRUAV_BUILD_DIR", os.path.join(ROOT, "build"))


def case(name):
    return next(c for c in CASES if c.name == name)


class BarTest(unittest.TestCase):
    def test_the_nominal_task_needs_more(self):
        self.assertTrue(case("mass_1.3").meets(0.95, [2.9, 1, 1]))
        self.assertFalse(case("mass_1.3").meets(0.949, [1, 1, 1]))
        self.assertFalse(case("nominal").meets(0.95, [1, 1, 1]))
        self.assertTrue(case("nominal").meets(0.99, [1, 1, 1]))
        self.assertFalse(case("motor_70").meets(1.0, [3.0, 1, 1]))  # strictly below 3 deg
        self.assertEqual(cases.bar_text(), ">= 95 % success and every mean |final angle| < 3 deg; "
                                           "the nominal task >= 99 %")

    def test_names_are_unique_and_configs_exist(self):
        names = [c.name for c in CASES]
        self.assertEqual(len(names), len(set(names)))
        self.assertEqual(names[:4], ["nominal", "mass_0.7", "mass_1.1", "mass_1.3"])
        for c in CASES:
            self.assertTrue(os.path.isfile(os.path.join(ROOT, c.config)), c.config)


class CeilingBarTest(unittest.TestCase):
    def test_how_each_case_is_measured(self):
        by = {c.name: c.ceiling_by for c in CASES}
        for name in ("turbulence_light", "turbulence_moderate", "sensor_noise", "motor_70"):
            self.assertEqual(by.pop(name), cases.MPC, name)
        self.assertEqual(set(by.values()), {cases.SEARCH})

    def test_a_full_ceiling_keeps_the_bar_and_a_lower_one_asks_for_its_margin(self):
        mass = case("mass_1.3")
        self.assertTrue(mass.meets_ceiling_bar(0.95, [2.9, 1, 1], 0.99))
        self.assertFalse(mass.meets_ceiling_bar(0.949, [1, 1, 1], 0.99))
        self.assertFalse(mass.meets_ceiling_bar(0.99, [3.0, 1, 1], 1.0))
        # Below 99 %: within 5 points of the ceiling, whatever the angles.
        self.assertTrue(mass.meets_ceiling_bar(0.764, [4, 4, 4], 0.814))
        self.assertFalse(mass.meets_ceiling_bar(0.763, [1, 1, 1], 0.814))
        self.assertEqual(mass.ceiling_bar_text(0.814), ">= 76.4 % (ceiling - 5)")
        self.assertEqual(mass.ceiling_bar_text(0.995), ">= 95 %, < 3 deg")
        # The nominal task needs its 99 % whatever its ceiling.
        nominal = case("nominal")
        self.assertFalse(nominal.meets_ceiling_bar(0.96, [1, 1, 1], 0.97))
        self.assertTrue(nominal.meets_ceiling_bar(0.99, [1, 1, 1], 0.97))


class ShellLinesTest(unittest.TestCase):
    def test_one_line_per_case_as_robustness_sh_reads_them(self):
        r = subprocess.run([sys.executable, "-B", "-m", "truavlib.cases"], capture_output=True,
                           text=True, check=True)
        lines = r.stdout.splitlines()
        self.assertEqual(len(lines), len(CASES))
        self.assertEqual(lines[0], "nominal|configs/cases/nominal.pbtxt|")
        self.assertIn("tilt_sine|configs/cases/nominal.pbtxt|--tilt-schedule sine", lines)
        self.assertEqual(lines[-1], "motor_70|configs/cases/motor_70.pbtxt|")


def summary(success, angle, seed=0, episodes=1000):
    stat = {"mean": angle, "mean_abs": angle}
    return {"success_rate": success, "final_roll_deg": stat, "final_pitch_deg": stat,
            "final_yaw_deg": stat, "final_speed_m_s": {"mean": 10.0}, "seed": str(seed),
            "episodes": episodes}


class TableTest(unittest.TestCase):
    def test_rows_in_the_cases_order_with_their_bar(self):
        with tempfile.TemporaryDirectory() as out:
            for c, s in (("nominal", 0.98), ("mass_0.7", 0.98), ("motor_70", 1.0)):
                os.makedirs(os.path.join(out, c))
                with open(os.path.join(out, c, "summary.json"), "w") as f:
                    json.dump(summary(s, 1.0), f)
            text = io.StringIO()
            with contextlib.redirect_stdout(text):
                robustness_table.main(out)
        lines = text.getvalue().splitlines()
        self.assertEqual(lines[2], "| nominal | 98.0 % | 1.00 / 1.00 / 1.00 | 10.00 | not met "
                                   "(>= 99 %, < 3 deg) |")
        self.assertEqual(lines[3], "| mass_0.7 | 98.0 % | 1.00 / 1.00 / 1.00 | 10.00 | met "
                                   "(>= 95 %, < 3 deg) |")
        self.assertEqual(lines[4], "| mass_1.1 | missing | | | |")
        self.assertEqual(len(lines), 2 + len(CASES) + 2)
        self.assertEqual(lines[-1], "2 of 3 cases meet their bar.")


class CeilingTableTest(unittest.TestCase):
    def write(self, out, rows, seed=0):
        for c, s in rows:
            os.makedirs(os.path.join(out, c))
            with open(os.path.join(out, c, "summary.json"), "w") as f:
                json.dump(summary(s, 1.0), f)
        path = os.path.join(out, "ceilings.json")
        with open(path, "w") as f:
            json.dump({"seed": seed, "episodes": 1000, "cases": {
                "nominal": {"ceiling": 1.0}, "mass_1.3": {"ceiling": 0.814},
                "motor_70": {"ceiling": 0.97}}}, f)
        return path

    def test_each_case_is_judged_against_its_ceiling(self):
        with tempfile.TemporaryDirectory() as out:
            path = self.write(out, (("nominal", 0.99), ("mass_1.3", 0.77), ("motor_70", 0.91),
                                    ("mass_0.7", 1.0)))
            text = io.StringIO()
            with contextlib.redirect_stdout(text):
                robustness_table.main(out, path)
        lines = text.getvalue().splitlines()
        self.assertEqual(lines[0], "| case | ceiling | success | mean abs final roll / pitch / yaw "
                                   "(deg) | final speed (m/s) | bar |")
        self.assertEqual(lines[2], "| nominal | 100.0 % | 99.0 % | 1.00 / 1.00 / 1.00 | 10.00 | "
                                   "met (>= 99 %, < 3 deg) |")
        self.assertIn("| mass_0.7 | missing | 100.0 % | 1.00 / 1.00 / 1.00 | 10.00 | not met "
                      "(no ceiling) |", lines)
        self.assertIn("| mass_1.3 | 81.4 % | 77.0 % | 1.00 / 1.00 / 1.00 | 10.00 | met "
                      "(>= 76.4 % (ceiling - 5)) |", lines)
        self.assertIn("| motor_70 | 97.0 % | 91.0 % | 1.00 / 1.00 / 1.00 | 10.00 | not met "
                      "(>= 92.0 % (ceiling - 5)) |", lines)
        self.assertEqual(lines[-1], "2 of 4 cases meet their bar.")

    def test_ceilings_of_another_seed_are_refused(self):
        with tempfile.TemporaryDirectory() as out:
            path = self.write(out, (("nominal", 0.99),), seed=5)
            with self.assertRaisesRegex(ValueError, "seed 0 and 1000 episodes, but the ceilings "
                                                    ".* are of seed 5"):
                with contextlib.redirect_stdout(io.StringIO()):
                    robustness_table.main(out, path)

    def test_a_file_that_is_not_ceilings_is_refused(self):
        with tempfile.TemporaryDirectory() as out:
            path = os.path.join(out, "ceilings.json")
            with open(path, "w") as f:
                f.write("{\"cases\": 3}")
            with self.assertRaisesRegex(ValueError, "not a ceilings.json"):
                robustness_table.main(out, path)


class SweepTest(unittest.TestCase):
    def test_every_case_is_a_point_of_its_sweep(self):
        marked = robustness_sweep.bar_cases()
        self.assertEqual([c.label for c, _, _ in marked][:2], ["nominal", "mass x0.7"])
        self.assertEqual([(s, v) for _, s, v in marked][-3:],
                         [("turbulence", 15.4), ("sensors", 1), ("motor", 0.7)])

    def test_the_sensor_sweep_scales_the_sensor_case_config(self):
        # A sensor case of its own (absolute config path), read through truav-config of this build.
        with tempfile.TemporaryDirectory() as d:
            config = os.path.join(d, "sensors.pbtxt")
            fields = " ".join(f"{f}: {0.001 * (i + 1):g}"
                              for i, f in enumerate(robustness_sweep.SENSOR_FIELDS))
            with open(config, "w") as f:
                f.write(f'base: "{ROOT}/configs/default.pbtxt"\n'
                        f"sim {{ disturbances {{ sensor_noise {{ {fields} delay_steps: 1 }} }} }}\n")
            saved = robustness_sweep.CASES
            robustness_sweep.CASES = [cases.Case("s", "s", config, (), "sensors", 1)]
            try:
                levels = robustness_sweep.sensor_levels(BUILD)
            finally:
                robustness_sweep.CASES = saved
        self.assertEqual(list(levels), robustness_sweep.SENSOR_FIELDS)
        for i, v in enumerate(levels.values()):
            self.assertAlmostEqual(v, 0.001 * (i + 1), places=12)

    def test_a_case_off_its_sweep_is_refused(self):
        saved = robustness_sweep.CASES
        robustness_sweep.CASES = saved + [cases.Case("mass_0.65", "mass x0.65", cases.NOMINAL_CONFIG,
                                                     ("--mass-scale", "0.65"), "mass", 0.65)]
        try:
            with self.assertRaisesRegex(ValueError, "mass_0.65: mass = 0.65 is not a point"):
                robustness_sweep.bar_cases()
        finally:
            robustness_sweep.CASES = saved


if __name__ == "__main__":
    unittest.main()
