"""deploy/experiments.sh (deploy/experiments.py) refuses a wrong plan or claims table before it
trains anything, naming what is wrong, and leaves no output directory behind."""
import json
import os
import shutil
import subprocess
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("TRUAV_BUILD_DIR", os.path.join(ROOT, "build"))
SHIPPED = os.path.join(ROOT, "deploy", "experiments")


class DriverRefusesTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = os.path.join(self.tmp.name, "plan")
        shutil.copytree(SHIPPED, self.dir)
        self.out = os.path.join(self.tmp.name, "out")

    def tearDown(self):
        self.tmp.cleanup()

    def edit(self, name, mutate):
        p = os.path.join(self.dir, name)
        with open(p) as f:
            data = json.load(f)
        mutate(data)
        with open(p, "w") as f:
            json.dump(data, f)

    def run_driver(self, *extra):
        return subprocess.run(
            [os.path.join(ROOT, "deploy", "experiments.sh"), "--quick", "--out", self.out,
             "--build-dir", BUILD, "--plan", os.path.join(self.dir, "plan.json"), *extra],
            capture_output=True, text=True, timeout=120)

    def refused(self, message, code=1, *extra):
        r = self.run_driver(*extra)
        self.assertEqual(r.returncode, code, r.stdout + r.stderr)
        self.assertIn(message, r.stderr)
        self.assertNotIn("[exp", r.stdout, "a stage started")
        self.assertFalse(os.path.exists(self.out), "an output directory was made")

    def test_a_plot_of_an_evaluation_the_plan_does_not_make(self):
        self.edit("plan.json", lambda d: d["plots"]["fig7_throttle.png"]["curves"][1][1].update(
            method="no_jiter"))
        self.refused("plots.fig7_throttle.png: curve 'without jitter cost': group 'methods' has no "
                     "method = no_jiter")

    def test_a_policy_the_training_does_not_keep(self):
        self.edit("plan.json", lambda d: d["modes"]["quick"].update(checkpoints=[30, "final"]))
        self.refused("iteration 30 is not a kept policy of proposed_s1, a 120-iteration run "
                     "keeping its policy every 25 iterations")

    def test_a_claim_with_an_unknown_metric_or_group(self):
        self.edit("claims.json", lambda d: d["claims"][7].update(metric="front_levels"))
        self.refused("claims.json: claims[7] (fig7_front_level): metric 'front_levels'")

    def test_a_claim_on_a_scale_that_is_not_evaluated(self):
        self.edit("claims.json", lambda d: next(c for c in d["claims"] if c["id"] == "fig11_jitter")
                  ["a"].update(x="0.4"))
        self.refused("fig11_jitter: a: group 'wheelbase' has no x = 0.4")

    def test_a_config_field_that_does_not_exist(self):
        self.edit("plan.json", lambda d: d["params"]["keep_every"].update(
            field="dist.keep_policy_every"))
        self.refused("dist.keep_policy_every: no such field 'keep_policy_every' in dist")

    def test_an_unknown_flag(self):
        self.refused("unrecognized arguments: --fast", 2, "--fast")


if __name__ == "__main__":
    unittest.main()
