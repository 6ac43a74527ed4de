"""deploy/report.py on made-up data: how a section judges its claims (each kind, gates, one
claim per item), and the robustness section on a made-up output directory: the warm-started
trainings' training time (with their base's), the sweep's table with its plot links rewritten,
and each further robust seed's case table."""
import json
import os
import tempfile
import unittest

import report  # deploy/report.py (deploy/ is on PYTHONPATH)
from experiments import claims as experiment_claims
from experiments import plan as experiment_plan
from test_plan import FIELDS, FakeConfigs
from truavlib import stats


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)


def metrics(rows):
    return "iteration,training_time_s,wall_time_s\n" + "".join(
        f"{i},{t},{t}\n" for i, t in rows)


class FakeEval:
    """What the claims' metrics read of an evaluation."""

    def __init__(self, att, energy, survival, pitch):
        self.att, self.energy, self.survival, self._pitch = att, energy, survival, pitch

    def abs_final(self, k):
        return self._pitch if k == "pitch" else 0.0


class JudgeTest(unittest.TestCase):
    def context(self, evals):
        plan = experiment_plan.build(experiment_plan.params("quick", FakeConfigs(FIELDS)))
        ctx = report.Context("/o", plan.P, plan, experiment_claims.TABLE, None)
        # Each evaluation the claims ask for, by its directory under eval/.
        ctx.ev = lambda group, **given: evals[plan.find_eval(group, given).out.split("/")[1]]
        return ctx

    def test_seeds_claims_with_their_gates(self):
        # (attitude error, energy, survival, |final pitch|) of both seeds of each method.
        evals = {}
        for m, (att, energy, survival, pitch) in {
                "proposed": (1.0, 0.50, 1.0, 1.0), "standard": (2.0, 0.49, 1.0, 1.5),
                "a2c": (9.0, 0.9, 0.0, 8.0)}.items():
            for s in (1, 2):
                evals[f"{m}_s{s}"] = FakeEval(att + 0.01 * s, energy + 0.001 * s, survival,
                                              pitch + 0.1 * s)
        ctx = self.context(evals)
        ctx.judge("fig13")
        verdicts = [(v[0], v[2]) for v in ctx.verdicts]
        self.assertEqual(verdicts, [
            ("Fig. 13", stats.SUPPORTED), ("Fig. 13", stats.SUPPORTED),
            ("Fig. 13", stats.SUPPORTED),
            # A2C falls in every episode: the energy gate makes its claims NOT TESTED.
            ("Fig. 14", stats.NOT_TESTED), ("Fig. 14", stats.NOT_TESTED),
            ("Fig. 14", stats.SUPPORTED), ("Fig. 15", stats.SUPPORTED)])
        self.assertIn("A2C's policies fall (survival 0.000)", ctx.verdicts[3][3])

    def test_one_claim_per_schedule_from_its_own_values(self):
        ctx = self.context({})
        good = {"vx": 9.0, "attitude": 1.0, "success": 0.95}
        ctx.judge("fig12", per_item={"linear": good, "power": dict(good, vx=7.0), "sine": good,
                                     "quadratic": good})
        self.assertEqual([(v[1], v[2]) for v in ctx.verdicts], [
            ("linear schedule: desired speed and small attitude deviation", stats.SUPPORTED),
            ("power schedule: desired speed and small attitude deviation", stats.NOT_SUPPORTED),
            ("sine schedule: desired speed and small attitude deviation", stats.SUPPORTED),
            ("quadratic schedule: desired speed and small attitude deviation", stats.SUPPORTED)])
        with self.assertRaisesRegex(report.ReportError, "fig12_schedule_sine: section fig12 "
                                                        "computed no values for 'sine'"):
            self.context({}).judge("fig12", per_item={"linear": good, "power": good})


class CriterionBarTest(unittest.TestCase):
    """The bar the report states is the one deploy/criterion.py wrote into criterion.json."""

    def bars(self, *bars):
        plan = experiment_plan.build(experiment_plan.params("quick", FakeConfigs(FIELDS)))
        with tempfile.TemporaryDirectory() as out:
            for s, bar in zip(plan.P.seeds, bars):
                write(os.path.join(out, f"train/proposed_s{s}/criterion/criterion.json"),
                      json.dumps({"bar": bar}))
            return report.criterion_bar(report.Context(out, plan.P, plan, None, None))

    def test_one_bar_for_every_seed(self):
        bar = {"min_success_rate": 0.95, "max_mean_abs_final_angle_deg": 1.5}
        self.assertEqual(self.bars(bar, bar), (0.95, 1.5))
        with self.assertRaisesRegex(report.ReportError, "judged by different bars"):
            self.bars(bar, dict(bar, max_mean_abs_final_angle_deg=2.0))
        with self.assertRaisesRegex(report.ReportError, "proposed_s2/criterion/criterion.json: "
                                                        "'bar' with min_success_rate"):
            self.bars(bar, {"min_success_rate": 0.95})


class RobustnessSectionTest(unittest.TestCase):
    def test_training_times_tables_and_plot_links(self):
        plan = experiment_plan.build(experiment_plan.params("quick", FakeConfigs(FIELDS)))
        with tempfile.TemporaryDirectory() as out:
            # default_s1 stopped at iteration 120 after 200.5 s; robust_s1 was resumed once (its
            # iteration 2 appears twice: the last row counts).
            write(os.path.join(out, "train/default_s1/metrics.csv"), metrics([(1, 2.0), (120, 200.5)]))
            write(os.path.join(out, "train/default_s2/metrics.csv"), metrics([(1, 2.0), (90, 190.0)]))
            write(os.path.join(out, "train/robust_s1/metrics.csv"),
                  metrics([(1, 202.0), (2, 204.0), (2, 205.0), (100, 700.25)]))
            write(os.path.join(out, "train/robust_s2/metrics.csv"), metrics([(1, 191.0), (80, 650.0)]))
            write(os.path.join(out, "robustness/robustness.md"),
                  "## Robustness\n\n| case | robust |\n|---|---|\n| nominal | 97 % |\n"
                  "![mass](plots/sweep_mass.png)\n")
            write(os.path.join(out, "robustness/robust_s2/table.md"), "| case | success |\n")
            ctx = report.Context(out, plan.P, plan, None, None)
            report.robustness(ctx)
            text = "\n".join(ctx.lines)
        self.assertIn("- robust_s1 (configs/robust.pbtxt, from default_s1): 100 iterations, 700 s in "
                      "all, of which 200 s are default_s1's (120 iterations)", text)
        self.assertIn("- robust_s2 (configs/robust.pbtxt, from default_s2): 80 iterations, 650 s in "
                      "all, of which 190 s are default_s2's (90 iterations)", text)
        self.assertIn("![mass](robustness/plots/sweep_mass.png)", text)
        self.assertIn("Robust controller, seed 2, on the same cases", text)
        # The training times sit in the robustness section, after the sweep and before the seeds.
        self.assertLess(text.index("## Robustness"), text.index("Warm-started trainings"))
        self.assertLess(text.index("![mass]"), text.index("Warm-started trainings"))
        self.assertLess(text.index("Warm-started trainings"), text.index("Robust controller, seed 2"))

    def test_a_missing_base_is_named(self):
        plan = experiment_plan.build(experiment_plan.params("quick", FakeConfigs(FIELDS)))
        with tempfile.TemporaryDirectory() as out:
            write(os.path.join(out, "train/robust_s1/metrics.csv"), metrics([(1, 2.0)]))
            ctx = report.Context(out, plan.P, plan, None, None)
            with self.assertRaisesRegex(Exception, "train/default_s1/metrics.csv: missing"):
                report.robustness(ctx)


if __name__ == "__main__":
    unittest.main()
