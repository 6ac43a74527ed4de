"""The shipped experiment plan (deploy/experiments/plan.py, built with deploy/truavlib/plan.py):
what each mode resolves to, the trainings and evaluations it holds, and the errors a wrong plan
gets (naming the training, evaluation or plot)."""
import dataclasses
import os
import unittest

from experiments import plan as experiment_plan
from truavlib.plan import (FINAL, PID, Criterion, Eval, Evaluate, Kept, Plan, PlanError, Policy,
                           RobustnessCases, Share, Sweep, Train, resolve)

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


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


def quick():
    return experiment_plan.params("quick", FakeConfigs(FIELDS))


def stage(plan, kind, label_start=""):
    return next(s for s in plan.stages if isinstance(s, kind) and s.label.startswith(label_start))


class ResolveTest(unittest.TestCase):
    def test_full_mode_reads_the_configs_and_derives_the_checkpoints(self):
        cfg = FakeConfigs(FIELDS)
        P = experiment_plan.params("full", cfg)
        self.assertEqual(P.iterations, 750)
        self.assertEqual(P.robust_iterations, 1000)
        self.assertEqual(P.default_iterations, 750)
        # The first kept policy, 750/9 and 750/3 rounded down to a kept policy, the last.
        self.assertEqual(P.checkpoints, [25, 75, 250, 750])
        self.assertEqual(P.seeds, [1, 2, 3])
        self.assertEqual(sorted(set(cfg.calls)), sorted(FIELDS))

    def test_quick_mode(self):
        P = quick()
        self.assertEqual((P.iterations, P.episodes, P.seeds), (120, 200, [1, 2]))
        self.assertEqual(P.checkpoints, [25, 50, 100, 120])
        self.assertEqual(P.robust_iterations, 50)
        self.assertEqual(P.schedules, ["linear", "power", "sine", "quadratic"])

    def test_unknown_mode_and_missing_keep_every(self):
        with self.assertRaisesRegex(PlanError, "no mode 'fast'"):
            experiment_plan.params("fast", FakeConfigs(FIELDS))
        values = dict(FIELDS)
        values[("configs/compare/proposed.pbtxt", "dist.keep_policy_every_iterations")] = 0
        with self.assertRaisesRegex(PlanError, "checkpoints: needs keep_every > 0"):
            experiment_plan.params("quick", FakeConfigs(values))

    def test_parameters_round_trip_through_experiments_json(self):
        P = quick()
        again = type(P).from_json(P.to_json(), "experiments.json")
        self.assertEqual(again, P)
        data = P.to_json()
        del data["seeds"]
        with self.assertRaisesRegex(PlanError, "experiments.json: field\\(s\\) seeds missing"):
            type(P).from_json(data, "experiments.json")


class ExpandTest(unittest.TestCase):
    def setUp(self):
        self.plan = experiment_plan.build(quick())
        self.runs = self.plan.runs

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
        self.assertIs(self.runs["robust_s2"].init_from, self.runs["default_s2"])
        self.assertIsNone(self.runs["default_s2"].init_from)

    def test_policy_files(self):
        r = self.runs["proposed_s1"]
        self.assertEqual(r.policy("/o"), "/o/train/proposed_s1/snapshots/iter_120.bin")
        self.assertEqual(r.policy("/o", 120), "/o/train/proposed_s1/snapshots/iter_120.bin")
        self.assertEqual(r.policy("/o", 25), "/o/train/proposed_s1/policies/policy-0000025.bin")
        self.assertEqual(r.checkpoint("/o"), "/o/train/proposed_s1/checkpoint.bin")

    def test_evaluations(self):
        fig6 = stage(self.plan, Evaluate, "fig6").evals
        self.assertEqual([e.out for e in fig6],
                         ["checkpoints/iter_25", "checkpoints/iter_50", "checkpoints/iter_100",
                          "checkpoints/iter_120", "paper_checkpoints/iter_20",
                          "paper_checkpoints/iter_60"])
        self.assertEqual(fig6[0].controller.flags("/o"),
                         ["--policy", "/o/train/proposed_s1/policies/policy-0000025.bin"])
        self.assertEqual(fig6[5].controller.flags("/o"),
                         ["--policy", "/o/train/paper_s1/snapshots/iter_60.bin"])
        mass = stage(self.plan, Evaluate, "fig9").evals
        self.assertEqual(len(mass), 2 * 6)
        self.assertEqual(mass[7].flags, ["--mass-scale", "0.8"])
        self.assertEqual(mass[7].vars, {"seed": "2", "x": "0.8"})
        self.assertEqual(mass[7].out, "mass/s2/m0.8")
        pid = stage(self.plan, Evaluate, "fig7").evals[-1]
        self.assertEqual((pid.group, pid.controller.flags("/o")), ("pid", ["--controller", "pid"]))

    def test_stages_in_order(self):
        kinds = [type(s).__name__ for s in self.plan.stages]
        self.assertEqual(kinds, ["TrainStage", "Criterion", "Criterion", "Evaluate", "Evaluate",
                                 "Evaluate", "Evaluate", "Evaluate", "TrainStage", "Sweep",
                                 "RobustnessCases"])
        sweep = stage(self.plan, Sweep)
        self.assertEqual([(n, c.flags("/o")) for n, c in sweep.controllers][1:],
                         [("default", ["--policy", "/o/train/default_s1/snapshots/iter_120.bin"]),
                          ("paper", ["--policy", "/o/train/proposed_s1/snapshots/iter_120.bin"]),
                          ("pid", ["--controller", "pid"])])
        cases = stage(self.plan, RobustnessCases)
        self.assertEqual((cases.out, cases.seed, cases.log),
                         ("robustness/robust_s2", 2, "robustness_s2.log"))
        crit = stage(self.plan, Criterion, "proposed_s2")
        self.assertEqual((crit.run.name, crit.log), ("proposed_s2", "criterion_s2.log"))

    def test_evaluations_are_found_by_group_and_variables(self):
        self.assertEqual(self.plan.eval_dir("/o", "wheelbase", {"seed": 1, "x": "0.5"}),
                         "/o/eval/wheelbase/s1/w0.5")
        with self.assertRaisesRegex(PlanError, "has no x = 0.7 \\(the plan evaluates x in 0.3, "
                                               "0.5, 1.0, 1.5, 2.0\\)"):
            self.plan.find_eval("wheelbase", {"seed": 1, "x": "0.7"})
        with self.assertRaisesRegex(PlanError, "indexed by \\['seed', 'x'\\], not \\['x'\\]"):
            self.plan.find_eval("mass", {"x": "1.0"})
        with self.assertRaisesRegex(PlanError, "no evaluation group 'masses'"):
            self.plan.find_eval("masses", {})

    def test_plot_curves(self):
        p = self.plan.plot_named("fig9_mass_curves.png")
        self.assertEqual([c.label for c in p.curves], ["mass x0.6", "mass x0.8", "mass x1.0",
                                                       "mass x1.1", "mass x1.2", "mass x1.4"])
        self.assertEqual((p.curves[0].group, p.curves[0].given), ("mass", {"seed": 1, "x": "0.6"}))
        self.assertEqual(len(self.plan.plot_named("fig14_throttle.png").signals), 4)
        self.assertEqual(self.plan.plot_named("fig6_paperb_throttle.png").title,
                         "Fig. 6, paper.pbtxt: throttle")
        self.plan.check_plots()
        with self.assertRaisesRegex(PlanError, "plot 'fig99.png' is not in the plan"):
            self.plan.plot_named("fig99.png")

    def test_every_evaluated_policy_is_kept(self):
        def keep(r):
            return r.dist.get("keep_policy_every_iterations", 25)

        self.plan.check_policies(keep)
        P = dataclasses.replace(quick(), paper_checkpoints=[20, 50, 60])
        with self.assertRaisesRegex(PlanError, "iteration 50 is not a kept policy of paper_s1, a "
                                               "60-iteration run keeping its policy every 20"):
            experiment_plan.build(P).check_policies(keep)


class MistakesTest(unittest.TestCase):
    """Plan's building blocks refuse what cannot run, naming it."""

    def setUp(self):
        self.plan = Plan(quick())
        self.a = self.plan.train(Train("a", "configs/default.pbtxt", 1, 10))

    def refused(self, message, f):
        with self.assertRaises(PlanError) as e:
            f()
        self.assertIn(message, str(e.exception))

    def test_each_mistake_is_named(self):
        self.refused("training 'a' is planned twice",
                     lambda: self.plan.train(Train("a", "configs/default.pbtxt", 2, 10)))
        self.refused("training 'b': config 'configs/defualt.pbtxt': no such file",
                     lambda: self.plan.train(Train("b", "configs/defualt.pbtxt", 1, 10)))
        self.refused("training 'c': iterations: must be >= 1",
                     lambda: self.plan.train(Train("c", "configs/default.pbtxt", 1, 0)))
        stray = Train("stray", "configs/default.pbtxt", 1, 10)
        self.refused("training 'd': init_from 'stray' is not a training planned before it",
                     lambda: self.plan.train(Train("d", "configs/default.pbtxt", 1, 10,
                                                   init_from=stray)))
        self.refused("evaluation 'x': policy of 'stray', which is not a training of the plan",
                     lambda: self.plan.evaluate("l", [Eval("g", {}, "x", "configs/default.pbtxt",
                                                           Policy(stray))]))
        self.plan.evaluate("l", [Eval("g", {"s": 1}, "g1", "configs/default.pbtxt", PID)])
        self.refused("evaluation 'g1b': group 'g' with {'s': '1'} is also 'g1'",
                     lambda: self.plan.evaluate("l", [Eval("g", {"s": 1}, "g1b",
                                                           "configs/default.pbtxt", PID)]))
        self.refused("evaluation 'g2': group 'g' is indexed by ['s'], not ['t']",
                     lambda: self.plan.evaluate("l", [Eval("g", {"t": 1}, "g2",
                                                           "configs/default.pbtxt", PID)]))
        self.refused("criterion 'c': 'stray' is not a training of the plan",
                     lambda: self.plan.criterion("c", stray, "configs/default.pbtxt", "c.log"))
        self.refused("sweep controller 'x': policy of 'stray'",
                     lambda: self.plan.sweep("s", "o", "l", [("x", Policy(stray))]))

    def test_checkpoint_specs(self):
        mode = dataclasses.replace(experiment_plan.MODES["quick"],
                                   checkpoints=[Kept(1), Share(1, 2), FINAL, 7])
        P = resolve("quick", mode, experiment_plan.SHARED, FakeConfigs(FIELDS))
        self.assertEqual(P.checkpoints, [25, 50, 120, 7])
        mode = dataclasses.replace(mode, checkpoints=[Kept(1), "last"])
        with self.assertRaisesRegex(PlanError, "checkpoints\\[1\\]: 'last' is not an iteration"):
            resolve("quick", mode, experiment_plan.SHARED, FakeConfigs(FIELDS))
        shared = dict(experiment_plan.SHARED, first_domian=40)
        del shared["first_domain"]
        with self.assertRaisesRegex(PlanError, "lack \\['first_domain'\\] and have unknown "
                                               "\\['first_domian'\\]"):
            resolve("quick", mode, shared, FakeConfigs(FIELDS))
        mode = dataclasses.replace(mode, iterations=0, checkpoints=[FINAL])
        with self.assertRaisesRegex(PlanError, "iterations: must be >= 1"):
            resolve("quick", mode, experiment_plan.SHARED, FakeConfigs(FIELDS))


if __name__ == "__main__":
    unittest.main()
