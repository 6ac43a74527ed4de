"""deploy/verdict.py, deploy/run.sh's last step: the results it lists are those the run directory
holds, and its test-set verdict is the one truav-eval wrote into summary.json."""
import contextlib
import io
import json
import os
import tempfile
import unittest

import verdict


def touch(path, text=""):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)


class VerdictTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.run = self.tmp.name
        for f in ("metrics.csv", "validation.csv", "training.png", "checkpoint.bin"):
            touch(os.path.join(self.run, f))
        os.makedirs(os.path.join(self.run, "logs"))
        stat = {"mean": 0.5, "mean_abs": 0.5}
        self.summary = {"episodes": 10, "success_rate": 1.0, "seed": "0",
                        "final_roll_deg": stat, "final_pitch_deg": stat, "final_yaw_deg": stat,
                        "final_speed_m_s": {"mean": 10.0, "mean_abs": 10.0},
                        "criterion": {"met": False, "min_success_rate": 0.99,
                                      "max_mean_abs_angle_deg": 1.5, "min_mean_speed_m_s": 9,
                                      "max_mean_speed_m_s": 11}}
        touch(os.path.join(self.run, "eval", "summary.json"), json.dumps(self.summary))
        touch(os.path.join(self.run, "criterion.json"),
              json.dumps({"met": False, "iteration": 40, "training_time_s": 12.0}))

    def tearDown(self):
        self.tmp.cleanup()

    def main(self):
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            verdict.sys.argv = ["verdict.py", self.run]
            verdict.main()
        return out.getvalue().splitlines()

    def test_lists_only_the_results_that_exist(self):
        lines = self.main()
        self.assertEqual(lines[0], f"[run] results in {self.run}: metrics.csv, validation.csv, "
                                   "training.png, checkpoint.bin, criterion.json, logs/, "
                                   "eval/summary.json")
        touch(os.path.join(self.run, "policy.bin"))
        self.assertIn("checkpoint.bin, policy.bin, criterion.json", verdict.results_line(self.run))

    def test_the_verdict_is_the_one_in_summary_json(self):
        # The statistics are within the bar; truav-eval's verdict says not met, and it rules.
        self.assertIn("the controller does NOT meet the criterion (>= 99 % success", self.main()[-1])
        self.summary["criterion"]["met"] = True
        touch(os.path.join(self.run, "eval", "summary.json"), json.dumps(self.summary))
        self.assertIn("the controller MEETS the criterion", self.main()[-1])


if __name__ == "__main__":
    unittest.main()
