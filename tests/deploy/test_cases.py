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
        self.assertEqual(names[:3], ["nominal", "mass_0.7", "mass_1.3"])
        for c in CASES:
            self.assertTrue(os.path.isfile(os.path.join(ROOT, c.config)), c.config)


class ShellLinesTest(unittest.TestCase):
    def test_one_line_per_case_as_robustness_sh_reads_them(self):
        r = subprocess.run([sys.executable, "-B", "-m", "truavlib.cases"], capture_output=True,
                           text=True, check=True)
        lines = r.stdout.splitlines()
        self.assertEqual(len(lines), len(CASES))
        self.assertEqual(lines[0], "nominal|configs/cases/nominal.pbtxt|")
        self.assertIn("tilt_sine|configs/cases/nominal.pbtxt|--tilt-schedule sine", lines)
        self.assertEqual(lines[-1], "motor_70|configs/cases/motor_70.pbtxt|")


def summary(success, angle):
    stat = {"mean": angle, "mean_abs": angle}
    return {"success_rate": success, "final_roll_deg": stat, "final_pitch_deg": stat,
            "final_yaw_deg": stat, "final_speed_m_s": {"mean": 10.0}}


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
        self.assertEqual(lines[4], "| mass_1.3 | missing | | | |")
        self.assertEqual(len(lines), 2 + len(CASES) + 2)
        self.assertEqual(lines[-1], "2 of 3 cases meet their bar.")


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
