"""deploy/truavlib/stats.py: each rule on values whose answer is worked out by hand, chosen so
that a wrong formula (population instead of sample variance, no division by n, a bar compared
the wrong way) gives another answer."""
import math
import unittest

from truavlib import stats


class SeedSpreadTest(unittest.TestCase):
    def test_sample_variance_and_mean_spread(self):
        self.assertAlmostEqual(stats.sample_var([0, 2, 4]), 4.0)  # population: 8/3
        self.assertAlmostEqual(stats.sample_sd([1, 3]), math.sqrt(2))
        self.assertEqual(stats.mean_spread([1.0, 2.0, 3.0]), "2 ± 1")
        self.assertEqual(stats.mean_spread([0.1234567]), "0.123")
        self.assertEqual(stats.mean_spread([]), "n/a")
        self.assertEqual(stats.mean_spread([10.0, 20.0]), "15 ± 7.1")
        with self.assertRaises(ValueError):
            stats.sample_var([1.0])

    def test_standard_error_of_the_difference(self):
        # sqrt(4/3 + 4/3): sample variances over their counts.
        self.assertAlmostEqual(stats.se_of_difference([0, 2, 4], [3, 5, 7]), math.sqrt(8 / 3))
        self.assertAlmostEqual(stats.se_of_difference([1, 3], [0, 0, 0, 0]), 1.0)

    def test_seed_compare_at_the_two_standard_error_boundary(self):
        a = [0.0, 2.0, 4.0]
        # d = -3.0, 2 se = 3.266 (2.667 with population variances): within the spread.
        self.assertEqual(stats.seed_compare(a, [3.0, 5.0, 7.0], "<"), stats.INCONCLUSIVE)
        # d = -3.5 > 3.266: the claimed sign, beyond the spread.
        self.assertEqual(stats.seed_compare(a, [3.5, 5.5, 7.5], "<"), stats.SUPPORTED)
        self.assertEqual(stats.seed_compare(a, [3.5, 5.5, 7.5], ">"), stats.CONTRADICTED)
        self.assertEqual(stats.seed_compare([3.5, 5.5, 7.5], a, ">"), stats.SUPPORTED)
        # One standard error is enough for d = 3.0 when asked.
        self.assertEqual(stats.seed_compare(a, [3.0, 5.0, 7.0], "<", standard_errors=1),
                         stats.SUPPORTED)

    def test_identical_seeds_are_inconclusive_not_supported(self):
        self.assertEqual(stats.seed_compare([1.0, 1.0], [1.0, 1.0], "<"), stats.INCONCLUSIVE)

    def test_one_seed_is_decided_by_the_sign_alone(self):
        self.assertEqual(stats.seed_compare([1.0], [2.0], "<"), "SUPPORTED (1 seed, sign only)")
        self.assertEqual(stats.seed_compare([1.0], [2.0, 2.1], ">"), "CONTRADICTED (1 seed, sign only)")
        with self.assertRaises(ValueError):
            stats.seed_compare([1.0], [2.0], "<=")

    def test_threshold_check_and_counts(self):
        self.assertEqual(stats.threshold(True), "SUPPORTED")
        self.assertEqual(stats.threshold(False), "NOT SUPPORTED")
        self.assertTrue(stats.check(0.975, ">=", 0.975))
        self.assertFalse(stats.check(0.975, ">", 0.975))
        with self.assertRaises(ValueError):
            stats.check(1, "=>", 0)
        self.assertEqual(stats.verdict_counts([stats.INCONCLUSIVE, "SUPPORTED (1 seed, sign only)",
                                               "SUPPORTED", "NOT TESTED"]),
                         {"INCONCLUSIVE": 1, "NOT TESTED": 1, "SUPPORTED": 2})


class PerStepTest(unittest.TestCase):
    def test_window_mean_weights_steps_by_the_episodes_flying(self):
        steps, n, v = [1, 2, 3, 4], [10, 10, 2, 0], [1.0, 2.0, 8.0, 100.0]
        # Steps 2..4: (10 * 2 + 2 * 8) / 12; step 4 has nobody flying.
        self.assertAlmostEqual(stats.window_mean(steps, n, v, 2, 4), 36 / 12)
        self.assertTrue(math.isnan(stats.window_mean(steps, n, v, 4, 9)))

    def test_last_share_first_reaching_and_repeated_iterations(self):
        self.assertAlmostEqual(stats.last_share(list(range(30)), 0.1), 28.0)  # the last 3
        self.assertAlmostEqual(stats.last_share([5.0, 7.0], 0.1), 7.0)  # at least one
        self.assertEqual(stats.first_reaching([10, 20, 30], [0.5, 0.98, 0.99], 0.975), 20.0)
        self.assertTrue(math.isnan(stats.first_reaching([10], [0.5], 0.975)))
        # Iterations 3-4 were redone after a resume from the checkpoint of iteration 2.
        self.assertEqual(stats.keep_last_per_iteration([1, 2, 3, 4, 3, 4, 5]), [0, 1, 4, 5, 6])

    def test_plateau_of_a_running_mean(self):
        # Running means over 2, ending at iterations 2..9: 0, 1, 2, 3, 4.5, 4.5, 4.5, 4 (range
        # 0..4.5). Within 0.1 of the range (>= 4.05): first at iteration 6 (of the values 4, 5),
        # where the mean ending at 5 (of 2, 4) is 3.
        its = [1, 2, 3, 4, 5, 6, 7, 8, 9]
        vals = [0, 0, 2, 2, 4, 5, 4, 5, 3]
        at, held = stats.plateau(its, vals, 2, 0.1, share=0.25)
        self.assertEqual(at, 6.0)
        # The last 25 % of the 8 means: 4.5 and 4 -> 4.25 of 4.5.
        self.assertAlmostEqual(held, 4.25 / 4.5)
        # Without the window's smoothing the first 5 would count.
        self.assertEqual(stats.plateau(its, [0, 0, 2, 2, 5, 3, 4, 4, 4], 1, 0.1)[0], 5.0)
        self.assertTrue(math.isnan(stats.plateau([1], [1.0], 2, 0.1)[0]))
        self.assertTrue(math.isnan(stats.plateau([1, 2, 3], [1.0, 1.0, 1.0], 2, 0.1)[1]))

    def test_coping_range_around_the_nominal_scale(self):
        survival = {"0.6": [0.5, 0.6], "0.8": [1.0, 0.96], "1.0": [1.0, 1.0], "1.2": [0.97, 0.95],
                    "1.4": [0.2, 0.1]}
        success = {"0.6": [0.5, 0.5], "0.8": [0.9, 0.9], "1.0": [1.0, 0.9], "1.2": [0.80, 0.9],
                   "1.4": [0.0, 0.0]}
        ok, rng, nominal = stats.coping(survival, success, 0.95, 0.9)
        self.assertAlmostEqual(nominal, 0.95)
        # 1.2: survival 0.96, success 0.85 < 0.9 x 0.95 = 0.855: does not cope.
        self.assertEqual(ok, {"0.6": False, "0.8": True, "1.0": True, "1.2": False, "1.4": False})
        self.assertEqual(rng, ("0.8", "1.0"))
        survival["1.0"] = [0.5, 0.5]
        self.assertIsNone(stats.coping(survival, success, 0.95, 0.9)[1])


class BarsTest(unittest.TestCase):
    def test_success_bar_of_criterion_py(self):
        self.assertTrue(stats.meets_success_bar(0.99, [1.9, 0.1, 1.99]))
        self.assertFalse(stats.meets_success_bar(0.989, [0.1, 0.1, 0.1]))
        self.assertFalse(stats.meets_success_bar(1.0, [0.1, 2.0, 0.1]))  # strictly below 2
        self.assertTrue(stats.meets_success_bar(0.95, [2.5, 0, 0], min_success=0.95, max_deg=3))

    def test_test_set_verdict_is_truav_evals(self):
        bar = {"min_success_rate": 0.99, "max_mean_abs_angle_deg": 2, "min_mean_speed_m_s": 8,
               "max_mean_speed_m_s": 12}
        # The numbers would pass the bar: the verdict is the one summary.json carries.
        summary = {"success_rate": 1.0, "criterion": dict(bar, met=False)}
        met, text = stats.test_verdict(summary)
        self.assertFalse(met)
        self.assertEqual(text, ">= 99 % success, mean |final angle| < 2 deg, mean speed in [8, 12] m/s")
        summary["criterion"]["met"] = True
        self.assertTrue(stats.test_verdict(summary)[0])
        with self.assertRaises(KeyError):
            stats.test_verdict({"success_rate": 1.0})


if __name__ == "__main__":
    unittest.main()
