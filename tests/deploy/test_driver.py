"""deploy/experiments.sh (python3 -m experiments) refuses a wrong plan or claims table before it
trains anything, naming what is wrong, and leaves no output directory behind."""
import dataclasses
import os
import subprocess
import tempfile
import types
import unittest

from experiments import claims as experiment_claims
from experiments import plan as experiment_plan
from experiments.__main__ import precheck, prepare
from test_plan import FIELDS, FakeConfigs
from truavlib import tools
from truavlib.claims import Claims, ClaimsError, group
from truavlib.plan import Curve, Field, PlanError, resolve

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("TRUAV_BUILD_DIR", os.path.join(ROOT, "build"))


def keep(run):
    return run.dist.get("keep_policy_every_iterations", 25)


def quick_plan(**change):
    P = dataclasses.replace(experiment_plan.params("quick", FakeConfigs(FIELDS)), **change)
    return experiment_plan.build(P)


def claims_with(cid, **change):
    t = experiment_claims.TABLE
    return Claims([dataclasses.replace(c, **change) if c.id == cid else c for c in t.claims],
                  t.sections, t.standard_errors, t.name)


class PrecheckTest(unittest.TestCase):
    def refused(self, message, plan=None, claims=experiment_claims.TABLE):
        with self.assertRaises((PlanError, ClaimsError)) as e:
            precheck(plan or quick_plan(), claims, keep)
        self.assertIn(message, str(e.exception))

    def test_the_shipped_plan_and_claims_pass(self):
        precheck(quick_plan(), experiment_claims.TABLE, keep)

    def test_a_plot_of_an_evaluation_the_plan_does_not_make(self):
        plan = quick_plan()
        i = next(i for i, p in enumerate(plan.plots) if p.name == "fig7_throttle.png")
        p = plan.plots[i]
        plan.plots[i] = dataclasses.replace(p, curves=[p.curves[0], Curve(
            "without jitter cost", "methods", {"method": "no_jiter", "seed": 1})])
        self.refused("plot fig7_throttle.png: curve 'without jitter cost': group 'methods' has no "
                     "method = no_jiter", plan)

    def test_a_policy_the_training_does_not_keep(self):
        self.refused("iteration 30 is not a kept policy of proposed_s1, a 120-iteration run "
                     "keeping its policy every 25 iterations", quick_plan(checkpoints=[30, 120]))

    def test_a_claim_with_an_unknown_metric_or_group(self):
        self.refused("experiments.claims: claims[7] (fig7_front_level): metric 'front_levels'",
                     claims=claims_with("fig7_front_level", metric="front_levels"))

    def test_a_claim_on_a_scale_that_is_not_evaluated(self):
        self.refused("fig11_jitter: a: group 'wheelbase' has no x = 0.4",
                     claims=claims_with("fig11_jitter", a=group("wheelbase", x="0.4")))


class ConfigFieldTest(unittest.TestCase):
    """The plan's config fields are read with truav-config of this build."""

    def test_a_config_field_that_does_not_exist(self):
        shared = dict(experiment_plan.SHARED,
                      keep_every=Field("configs/compare/proposed.pbtxt", "dist.keep_policy_every"))
        module = types.SimpleNamespace(
            params=lambda mode, ci: resolve(mode, experiment_plan.MODES[mode], shared, ci),
            build=experiment_plan.build)
        with self.assertRaisesRegex(tools.ToolError,
                                    "dist.keep_policy_every: no such field 'keep_policy_every' in dist"):
            prepare("quick", BUILD, plan_module=module)

    def test_the_shipped_plan_reads_its_fields(self):
        plan = prepare("full", BUILD)
        self.assertEqual(plan.P.keep_every, tools.config_int(
            BUILD, os.path.join(ROOT, "configs/compare/proposed.pbtxt"),
            "dist.keep_policy_every_iterations"))
        self.assertEqual(plan.P.checkpoints[-1], plan.P.iterations)


class CommandLineTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.out = os.path.join(self.tmp.name, "out")

    def tearDown(self):
        self.tmp.cleanup()

    def run_driver(self, *extra):
        return subprocess.run([os.path.join(ROOT, "deploy", "experiments.sh"), "--quick", "--out",
                               self.out, *extra], capture_output=True, text=True, timeout=120)

    def refused(self, message, code, *extra):
        r = self.run_driver(*extra)
        self.assertEqual(r.returncode, code, r.stdout + r.stderr)
        self.assertIn(message, r.stderr)
        self.assertNotIn("[exp", r.stdout, "a stage started")
        self.assertFalse(os.path.exists(self.out), "an output directory was made")

    def test_an_unknown_flag(self):
        self.refused("unrecognized arguments: --fast", 2, "--build-dir", BUILD, "--fast")

    def test_a_build_directory_without_the_programs(self):
        empty = os.path.join(self.tmp.name, "build")
        os.makedirs(os.path.join(empty, "bin"))
        self.refused("truav-launch: not built in", 1, "--build-dir", empty)


if __name__ == "__main__":
    unittest.main()
