"""deploy/truavlib/plan.py with the shipped plan: what each mode resolves to, the trainings and
evaluations it expands into, and the errors a wrong plan gets (naming the entry)."""
import copy
import json
import os
import unittest

from truavlib.plan import Plan, PlanError, fmt, loops

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PATH = os.path.join(ROOT, "deploy", "experiments", "plan.json")


class FakeConfigs:
    """config_int stand-in: the fields the plan reads, recorded."""

    def __init__(self, values):
        self.values, self.calls = values, []

    def __call__(self, config, field):
        self.calls.append((os.path.relpath(config, ROOT), field))
        return self.values[(os.path.relpath(config, ROOT), field)]


FIELDS = {("configs/compare/proposed.pbtxt", "dist.max_iterations"): 750,
          ("configs/compare/proposed.pbtxt", "dist.keep_policy_every_iterations"): 25,
          ("configs/default.pbtxt", "dist.max_iterations"): 750,
          ("configs/robust.pbtxt", "dist.max_iterations"): 1000}


def plan_data():
    with open(PATH) as f:
        return json.load(f)


class ResolveTest(unittest.TestCase):
    def test_full_mode_reads_the_configs_and_derives_the_checkpoints(self):
        cfg = FakeConfigs(FIELDS)
        P = Plan(PATH).resolve("full", cfg)
        self.assertEqual(P["iterations"], 750)
        self.assertEqual(P["robust_iterations"], 1000)
        self.assertEqual(P["default_iterations"], 750)
        # The first kept policy, 750/9 and 750/3 rounded down to a kept policy, the last.
        self.assertEqual(P["checkpoints"], [25, 75, 250, 750])
        self.assertEqual(P["seeds"], [1, 2, 3])
        self.assertEqual(sorted(cfg.calls), sorted(FIELDS))

    def test_quick_mode(self):
        P = Plan(PATH).resolve("quick", FakeConfigs(FIELDS))
        self.assertEqual((P["iterations"], P["episodes"], P["seeds"]), (120, 200, [1, 2]))
        self.assertEqual(P["checkpoints"], [25, 50, 100, 120])
        self.assertEqual(P["robust_iterations"], 120)

    def test_unknown_mode_and_missing_keep_every(self):
        with self.assertRaisesRegex(PlanError, "no mode 'fast'"):
            Plan(PATH).resolve("fast", FakeConfigs(FIELDS))
        values = dict(FIELDS)
        values[("configs/compare/proposed.pbtxt", "dist.keep_policy_every_iterations")] = 0
        with self.assertRaisesRegex(PlanError, "checkpoints: needs keep_every > 0"):
            Plan(PATH).resolve("quick", FakeConfigs(values))


class ExpandTest(unittest.TestCase):
    def setUp(self):
        self.plan = Plan(PATH)
        self.P = self.plan.resolve("quick", FakeConfigs(FIELDS))
        self.runs = self.plan.runs(self.P)

    def test_trainings(self):
        names = list(self.runs)
        self.assertEqual(len(names), 5 * 2 + 1 + 2 + 2)
        self.assertEqual(names[:3], ["proposed_s1", "proposed_s2", "standard_s1"])
        self.assertEqual(names[-5:], ["paper_s1", "default_s1", "default_s2", "robust_s1", "robust_s2"])
        paper = self.runs["paper_s1"]
        self.assertEqual((paper.iterations, paper.total_iterations, paper.seed), (60, None, 1))
        self.assertEqual(paper.dist, {"envs_per_actor": 80, "keep_policy_every_iterations": 20})
        a2c = self.runs["a2c_s2"]
        self.assertEqual((a2c.config, a2c.seed, a2c.total_iterations, a2c.index),
                         ("configs/compare/a2c.pbtxt", 2, 120, 5))
        self.assertEqual(self.runs["robust_s2"].stage, 7)

    def test_policy_files(self):
        r = self.runs["proposed_s1"]
        self.assertEqual(r.policy("/o"), "/o/train/proposed_s1/snapshots/iter_120.bin")
        self.assertEqual(r.policy("/o", 120), "/o/train/proposed_s1/snapshots/iter_120.bin")
        self.assertEqual(r.policy("/o", 25), "/o/train/proposed_s1/policies/policy-0000025.bin")

    def test_evaluations(self):
        st = self.plan.stages()
        fig6 = self.plan.evals(st[2], 2, self.P, self.runs, "/o")
        self.assertEqual([os.path.relpath(e.out, "/o/eval") for e in fig6],
                         ["checkpoints/iter_25", "checkpoints/iter_50", "checkpoints/iter_100",
                          "checkpoints/iter_120", "paper_checkpoints/iter_20",
                          "paper_checkpoints/iter_60"])
        self.assertEqual(fig6[0].controller,
                         ["--policy", "/o/train/proposed_s1/policies/policy-0000025.bin"])
        self.assertEqual(fig6[5].controller, ["--policy", "/o/train/paper_s1/snapshots/iter_60.bin"])
        mass = self.plan.evals(st[4], 4, self.P, self.runs, "/o")
        self.assertEqual(len(mass), 2 * 6)
        self.assertEqual(mass[7].flags, ["--mass-scale", "0.8"])
        self.assertEqual(mass[7].vars, {"seed": 2, "x": "0.8"})
        pid = self.plan.evals(st[3], 3, self.P, self.runs, "/o")[-1]
        self.assertEqual((pid.group, pid.controller), ("pid", ["--controller", "pid"]))

    def test_group_dirs_are_checked_against_what_is_evaluated(self):
        self.assertEqual(self.plan.group_dir("/o", "wheelbase", {"seed": 1, "x": "0.5"}, self.P),
                         "/o/eval/wheelbase/s1/w0.5")
        with self.assertRaisesRegex(PlanError, "has no x = 0.7 \\(the plan evaluates x in 0.3, "
                                               "0.5, 1.0, 1.5, 2.0\\)"):
            self.plan.group_dir("/o", "wheelbase", {"seed": 1, "x": "0.7"}, self.P)
        with self.assertRaisesRegex(PlanError, "indexed by \\['seed', 'x'\\], not \\['x'\\]"):
            self.plan.group_dir("/o", "mass", {"x": "1.0"}, self.P)
        with self.assertRaisesRegex(PlanError, "no evaluation group 'masses'"):
            self.plan.group_dir("/o", "masses", {}, self.P)

    def test_plot_curves(self):
        curves = self.plan.plot_curves("fig9_mass_curves.png", self.P)
        self.assertEqual([c[0] for c in curves], ["mass x0.6", "mass x0.8", "mass x1.0", "mass x1.1",
                                                  "mass x1.2", "mass x1.4"])
        self.assertEqual(curves[0][1:], ("mass", {"seed": "1", "x": "0.6"}))
        self.assertEqual(len(self.plan.plot_signals("fig14_throttle.png")), 4)

    def test_every_evaluated_policy_is_kept(self):
        self.plan.check_policies(self.P, self.runs, lambda r: r.dist.get(
            "keep_policy_every_iterations", 25))
        with self.assertRaisesRegex(PlanError, "iteration 50 is not a kept policy of paper_s1, a "
                                               "60-iteration run keeping its policy every 20"):
            P = dict(self.P, paper_checkpoints=[20, 50, 60])
            self.plan.check_policies(P, self.runs, lambda r: r.dist.get(
                "keep_policy_every_iterations", 25))


class MalformedPlanTest(unittest.TestCase):
    def refused(self, mutate, message, resolve=True):
        data = plan_data()
        mutate(data)
        with self.assertRaises(PlanError) as e:
            p = Plan.from_data(data, "plan.json")
            P = p.resolve("quick", FakeConfigs(FIELDS))
            runs = p.runs(P)
            for i, st in enumerate(p.stages()):
                if st["kind"] == "evaluate":
                    p.evals(st, i, P, runs, "/o")
        self.assertIn(message, str(e.exception))

    def test_each_mistake_is_named(self):
        self.refused(lambda d: d["stages"][0].update(run=[]), "plan.json: stages[0]: unknown key(s) run")
        self.refused(lambda d: d["stages"][2]["evals"][0].update(out="checkpoints/iter_{kk}"),
                     "stages[2].evals[0].out: {kk} in 'checkpoints/iter_{kk}' is not a parameter")
        self.refused(lambda d: d["stages"][3]["evals"][0].update(config="configs/compare/{method}x.pbtxt"),
                     "config 'configs/compare/proposedx.pbtxt': no such file")
        self.refused(lambda d: d["stages"][4]["evals"][0]["policy"].update(run="propsed_s{seed}"),
                     "stages[4].evals[0].policy.run: 'propsed_s1' is not a training of the plan")
        self.refused(lambda d: d["stages"][0]["runs"].append(copy.deepcopy(d["stages"][0]["runs"][1])),
                     "training 'paper_s1' is planned twice")
        self.refused(lambda d: d["modes"]["quick"].update(iterations=0), "iterations: must be >= 1")
        self.refused(lambda d: d["modes"]["quick"].update(checkpoints=[{"kept": 1}, "last"]),
                     "checkpoints[1]: 'last' is not an iteration")
        self.refused(lambda d: d["stages"][1].update(kind="criteria"), "'kind' must be one of")
        self.refused(lambda d: d["stages"][3]["evals"][1].update(policy={"run": "proposed_s1"}),
                     "give exactly one of 'policy' and 'controller'")
        self.refused(lambda d: d["stages"][4]["evals"][0].update(**{"for": {"seed": "sedes"}}),
                     "'sedes' is not a parameter or loop variable")
        self.refused(lambda d: d["modes"]["quick"].update(eval_seed=1), "eval_seed: also in params")
        self.refused(lambda d: d["stages"][0]["runs"][0].update(init_from={"run": "paper_s1"}),
                     "init_from.run: 'paper_s1' is not a training planned before 'proposed_s1'")
        self.refused(lambda d: d["stages"][0]["runs"][1].update(init_from="proposed_s1"),
                     'stages[0].runs[1].init_from: expected {"run": NAME}')

    def test_a_warm_start_names_an_earlier_training(self):
        p = Plan.from_data(plan_data(), "plan.json")
        runs = p.runs(p.resolve("quick", FakeConfigs(FIELDS)))
        self.assertEqual(runs["robust_s2"].init_from, "default_s2")
        self.assertIsNone(runs["default_s2"].init_from)
        self.assertEqual(runs["default_s2"].checkpoint("/o"), "/o/train/default_s2/checkpoint.bin")
        self.assertLess(runs["default_s2"].index, runs["robust_s1"].index)


class FormatTest(unittest.TestCase):
    def test_lists_print_as_their_items_and_slices(self):
        ns = {"seeds": [1, 2, 3], "x": "0.5"}
        self.assertEqual(fmt("seeds {seeds}, first {seeds[0]}, x{x}", ns, "w"),
                         "seeds 1 2 3, first 1, x0.5")
        self.assertEqual([d["s"] for d in loops({"for": {"s": "seeds[1:]"}}, ns, "w")], [2, 3])
        with self.assertRaisesRegex(PlanError, "loop variable 'x' hides the parameter"):
            loops({"for": {"x": "seeds"}}, ns, "w")


if __name__ == "__main__":
    unittest.main()
