"""deploy/truavlib/claims.py with the shipped claims table (deploy/experiments/claims.py): it
passes its checks, every claim is judged by its rule from the values given, and a malformed table
is refused naming the claim."""
import dataclasses
import unittest

from experiments import claims as experiment_claims
from experiments.plan import SECTIONS
from truavlib import stats
from truavlib.claims import Claims, ClaimsError, Cond
from truavlib.evaldata import METRICS


def claim(table, cid):
    return next(c for c in table.claims if c.id == cid)


class ShippedTableTest(unittest.TestCase):
    def setUp(self):
        self.c = experiment_claims.TABLE
        self.c.check(SECTIONS, list(METRICS))

    def test_sections_in_report_order(self):
        order = [c.section for c in self.c.claims]
        self.assertEqual(order, sorted(order, key=SECTIONS.index))
        self.assertEqual(len(self.c.of_section("fig7")), 5)
        self.assertEqual(self.c.standard_errors, 2.0)

    def test_threshold_claim_with_a_param_bound(self):
        c = claim(self.c, "fig5_no_falls")
        values = {"min_surviving_share": 0.975, "shares": "['0.975']", "first": "77 ± 11"}
        text, v, ev = self.c.judge_threshold(c, values)
        self.assertEqual(v, stats.SUPPORTED)  # the bound is the section's survive_bar, inclusive
        self.assertEqual(ev, "surviving share of the last 10 % of iterations per seed ['0.975'], "
                             "first reached ≥ 0.975 at iteration 77 ± 11")
        values["min_surviving_share"] = 0.9749
        self.assertEqual(self.c.judge_threshold(c, values)[1], stats.NOT_SUPPORTED)

    def test_requires_makes_a_claim_not_tested(self):
        c = claim(self.c, "fig5_paper_1500")
        values = {"last_iteration": 60, "share_at_iteration": None, "last_length": 81.44,
                  "last_share": 0.0}
        text, v, ev = self.c.judge_threshold(c, values)
        self.assertEqual(v, stats.NOT_TESTED)
        self.assertEqual(ev, "the run stops at iteration 60; mean episode length there 81.4 of "
                             "200, surviving share 0.000")
        values.update(last_iteration=2000, share_at_iteration=0.99)
        self.assertEqual(self.c.judge_threshold(c, values),
                         (text, stats.SUPPORTED, "surviving share around iteration 1500: 0.990"))
        values["share_at_iteration"] = 0.5
        self.assertEqual(self.c.judge_threshold(c, values)[1], stats.NOT_SUPPORTED)

    def test_the_maximum_reward_after_5000_iterations_of_8000(self):
        c = claim(self.c, "fig5_paper_max_reward")
        values = {"last_iteration": 1000, "max_reward_iteration": 900.0, "max_reward_held": 1.0}
        text, v, ev = self.c.judge_threshold(c, values)
        self.assertEqual(v, stats.NOT_TESTED)
        self.assertEqual(ev, "the run stops at iteration 1000 of the paper's 8000")
        values.update(last_iteration=8000, max_reward_iteration=5200.0, max_reward_held=0.93)
        self.assertEqual(self.c.judge_threshold(c, values), (
            text, stats.SUPPORTED, "the return's 100-iteration running mean comes within 2 % of "
            "its range of its maximum at iteration 5200 and keeps 0.93 of its range over the last "
            "10 % of iterations"))
        # Reached far earlier or later than 5000 +- 20 %, or not held: not supported.
        for k, x in (("max_reward_iteration", 3999.0), ("max_reward_iteration", 6001.0),
                     ("max_reward_held", 0.89)):
            self.assertEqual(self.c.judge_threshold(c, dict(values, **{k: x}))[1],
                             stats.NOT_SUPPORTED, (k, x))

    def test_every_condition_must_hold_and_nan_fails(self):
        c = claim(self.c, "fig6_attitude_improves")
        base = {"last_attitude": 3.4, "last_minus_best_earlier_attitude": -0.1,
                "attitudes": "x", "checkpoints": "[25]", "first_iteration": 25}
        self.assertEqual(self.c.judge_threshold(c, base)[1], stats.SUPPORTED)
        self.assertEqual(self.c.judge_threshold(c, dict(base, last_attitude=5.0))[1],
                         stats.NOT_SUPPORTED)
        self.assertEqual(self.c.judge_threshold(c, dict(base, last_minus_best_earlier_attitude=0.0))[1],
                         stats.NOT_SUPPORTED)
        self.assertEqual(self.c.judge_threshold(c, dict(base, last_attitude=float("nan")))[1],
                         stats.NOT_SUPPORTED)

    def test_claim_text_and_evidence_take_the_values(self):
        c = claim(self.c, "fig12_schedule_sine")
        self.assertEqual([x.item for x in self.c.of_section("fig12")],
                         ["linear", "power", "sine", "quadratic"])
        text, v, ev = self.c.judge_threshold(c, {"x": "sine", "vx": 8.0, "attitude": 4.99,
                                                 "success": 0.9})
        self.assertEqual(text, "sine schedule: desired speed and small attitude deviation")
        self.assertEqual(v, stats.SUPPORTED)
        self.assertEqual(ev, "vx 8.00 m/s, attitude error 4.99°, success 0.900")
        self.assertEqual(self.c.judge_threshold(c, {"x": "sine", "vx": 7.99, "attitude": 1,
                                                    "success": 1})[1], stats.NOT_SUPPORTED)

    def test_rule_texts_take_the_section_params(self):
        self.assertIn("survival ≥ 95 % and success ≥ 90 % of its success", self.c.rule_text("fig9"))
        self.assertIn("(0.9-1.1)", self.c.rule_text("fig9"))
        self.assertIn("by less than 1 m/s, 3° and 0.5 m", self.c.rule_text("fig10"))
        self.assertIn("survival < 50 %", self.c.rule_text("fig6"))
        self.assertIsNone(self.c.rule_text("fig7"))

    def test_seeds_claim_uses_the_seed_rule(self):
        c = claim(self.c, "fig15_proposed_vs_standard")
        text, v, ev = self.c.judge_seeds(c, [1.0, 1.2], [3.0, 3.1])
        self.assertEqual(v, stats.SUPPORTED)
        self.assertEqual(ev, "attitude error 1.1 ± 0.14° vs 3.05 ± 0.071°")
        self.assertEqual(self.c.judge_seeds(c, [1.0, 3.0], [2.0, 4.0])[1], stats.INCONCLUSIVE)
        self.assertEqual(self.c.judge_seeds(c, [3.0, 3.1], [1.0, 1.2])[1], stats.CONTRADICTED)

    def test_a_failing_gate_decides_first(self):
        c = claim(self.c, "fig14_a2c_vs_proposed")
        text, v, ev = self.c.judge_seeds(c, [0.9, 0.95], [0.5, 0.51], gate_values=[0.0, 0.01])
        self.assertEqual(v, stats.NOT_TESTED)
        self.assertEqual(ev, "A2C's policies fall (survival 0.005), so their throttle over the few "
                             "flown steps is not comparable; mean throttle 0.925 ± 0.035 vs "
                             "0.505 ± 0.0071")
        self.assertEqual(self.c.judge_seeds(c, [0.9, 0.95], [0.5, 0.51], gate_values=[0.5, 0.5])[1],
                         stats.SUPPORTED)
        pitch = claim(self.c, "fig13_a2c_pitch")
        # Larger than proposed's beyond the spread, but not above 5 degrees.
        self.assertEqual(self.c.judge_seeds(pitch, [4.0, 4.1], [1.0, 1.1], gate_values=[4.0, 4.1])[1],
                         stats.NOT_SUPPORTED)

    def test_a_value_the_section_did_not_compute_is_an_error(self):
        c = claim(self.c, "fig9_mass")
        with self.assertRaisesRegex(ClaimsError, "fig9_mass: value 'not_coping_in_range' was not "
                                                 "computed by section fig9"):
            self.c.judge_threshold(c, {"coping": "x"})


class MalformedTableTest(unittest.TestCase):
    def refused(self, cid, message, standard_errors=2, extra=(), **change):
        """The shipped table with claim `cid` changed by `change`, checked."""
        table = experiment_claims.TABLE
        claims = [dataclasses.replace(c, **change) if c.id == cid else c for c in table.claims]
        broken = Claims(claims + list(extra), table.sections, standard_errors, "claims")
        with self.assertRaises(ClaimsError) as e:
            broken.check(SECTIONS, list(METRICS))
        self.assertIn(message, str(e.exception))

    def test_each_mistake_is_named(self):
        self.refused("fig7_jitter", "claims[11] (fig7_jitter): metric 'jiter': must be one of",
                     metric="jiter")
        self.refused("fig8_roll", "(fig8_roll): direction must be '<' or '>'", direction="<=")
        self.refused("fig9_mass", "(fig9_mass): condition 0: op '=<'",
                     conditions=[Cond("not_coping_in_range", "=<", 0)])
        self.refused("fig5_no_falls",
                     "(fig5_no_falls): condition 0: bound 'surviv' is not a numeric param",
                     conditions=[Cond("min_surviving_share", ">=", "surviv")])
        self.refused("fig6_less_energy",
                     "(fig6_less_energy): 'requires' needs an 'untested_evidence' text",
                     untested_evidence=None)
        self.refused("fig12_schedule_sine", "section 'fig11' is not a report section",
                     section="fig11")
        pitch = claim(experiment_claims.TABLE, "fig13_a2c_pitch")
        self.refused("fig13_a2c_pitch", "gate.otherwise must be one of",
                     gate=dataclasses.replace(pitch.gate, otherwise="MAYBE"))
        self.refused("fig9_mass", "(fig9_mass): 'conditions' must be a non-empty list", conditions=[])
        self.refused("fig5_no_falls", "id 'fig5_no_falls' is used twice",
                     extra=[claim(experiment_claims.TABLE, "fig5_no_falls")])
        self.refused("fig5_no_falls", "the seed rule's standard errors must be a number > 0",
                     standard_errors=0)
        self.refused("fig7_jitter", "'evidence' missing or not a string", evidence="")


if __name__ == "__main__":
    unittest.main()
