"""deploy/report.py's robustness section on a made-up output directory: the warm-started
trainings' training time (with their base's), the sweep's table with its plot links rewritten,
and each further robust seed's case table."""
import os
import tempfile
import unittest

import report  # deploy/report.py (deploy/ is on PYTHONPATH)
from experiments import plan as experiment_plan
from test_plan import FIELDS, FakeConfigs


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)


def metrics(rows):
    return "iteration,training_time_s,wall_time_s\n" + "".join(
        f"{i},{t},{t}\n" for i, t in rows)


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
