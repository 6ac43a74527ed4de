"""The PyTorch peer (deploy/torch_ppo.py): its GAE on hand-computed values (terminated and
truncated kept apart), its criterion rule, and a smoke run of a few iterations that must count
its steps, check and test as configured, and repeat itself exactly for the same seed."""
import json
import os
import unittest

import numpy as np

import torch_ppo
from support import DEFAULT, read_csv, temp_dir


class GaeTest(unittest.TestCase):
    def test_hand_computed(self):
        gamma, lam = 0.9, 0.8
        # Two environments, three steps. Env 0 runs on (bootstrapped from next_value 2); env 1
        # is truncated at t=0 (V(final obs) = 4), then terminated at t=2.
        rewards = np.array([[1.0, 1.0], [1.0, 2.0], [1.0, 3.0]])
        values = np.array([[0.5, 1.0], [0.5, 1.0], [0.5, 1.0]])
        final_values = np.array([[0.0, 4.0], [0.0, 0.0], [0.0, 0.0]])
        terminated = np.array([[False, False], [False, False], [False, True]])
        truncated = np.array([[False, True], [False, False], [False, False]])
        adv, ret = torch_ppo.gae(rewards, values, np.array([2.0, 7.0]), final_values, terminated,
                                 truncated, gamma, lam)
        # Env 0: delta_2 = 1 + 0.9 * 2 - 0.5 = 2.3, delta_1 = delta_0 = 1 + 0.9 * 0.5 - 0.5 = 0.95.
        e0 = [0.95 + 0.72 * (0.95 + 0.72 * 2.3), 0.95 + 0.72 * 2.3, 2.3]
        # Env 1: t=2 terminated: 3 - 1 = 2; t=1: 2 + 0.9 * 1 - 1 + 0.72 * 2 = 3.34; t=0
        # truncated: 1 + 0.9 * 4 - 1 = 3.6, the chain cut there (next_value 7 is never used).
        e1 = [3.6, 3.34, 2.0]
        np.testing.assert_allclose(adv[:, 0], e0, rtol=1e-12)
        np.testing.assert_allclose(adv[:, 1], e1, rtol=1e-12)
        np.testing.assert_allclose(ret, adv + values, rtol=1e-12)


class CriterionTest(unittest.TestCase):
    """The peer stops on the verdict truav-eval's judgement wrote into the summary, not on a rule
    of its own, with the stop's margin (stop_success_rate) as truav's learner applies it."""

    def summary(self, met, success=0.995):
        return {"success_rate": success, "criterion": {
            "met": met, "min_success_rate": 0.99, "max_mean_abs_angle_deg": 1.5,
            "min_mean_speed_m_s": 9, "max_mean_speed_m_s": 11}}

    def test_reads_the_verdict(self):
        self.assertTrue(torch_ppo.criterion_met(self.summary(True), {}))
        self.assertFalse(torch_ppo.criterion_met(self.summary(False), {}))
        with self.assertRaises(KeyError):  # a summary of a config without a dist section
            torch_ppo.criterion_met({"success_rate": 1.0}, {})

    def test_applies_the_stops_margin(self):
        crit = {"stop_success_rate": 0.996}
        self.assertFalse(torch_ppo.criterion_met(self.summary(True, 0.995), crit))
        self.assertTrue(torch_ppo.criterion_met(self.summary(True, 0.996), crit))
        self.assertFalse(torch_ppo.criterion_met(self.summary(False, 0.999), crit))


class SmokeTest(unittest.TestCase):
    def config(self):
        path = os.path.join(temp_dir(self), "tiny.pbtxt")
        with open(path, "w") as f:
            f.write(f'format_version: 3\nbase: "{DEFAULT}"\n'
                    "learn { num_envs: 4 steps_per_rollout: 16 total_iterations: 3 epochs: 2\n"
                    "        num_minibatches: 2 policy_net { hidden_width: 16 }\n"
                    "        value_net { hidden_width: 16 } }\n"
                    "dist { stop_at_criterion { every_iterations: 2 episodes: 6 } }\n")
        return path

    def run_peer(self, config):
        out = os.path.join(temp_dir(self), "peer")
        result = torch_ppo.train(config, out, iterations=3, threads=1, test_episodes=7,
                                 test_seed=5, log=lambda *_: None)
        return out, result

    def test_a_few_iterations(self):
        config = self.config()
        out, result = self.run_peer(config)
        rows = read_csv(os.path.join(out, "metrics.csv"))
        self.assertEqual([int(r["env_steps"]) for r in rows], [64, 128, 192])
        self.assertEqual((result["iterations"], result["env_steps"]), (3, 192))
        checks = read_csv(os.path.join(out, "validation.csv"))
        self.assertEqual([int(r["iteration"]) for r in checks], [2])
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
        self.assertEqual((summary["episodes"], summary["seed"]), (7, "5"))
        self.assertEqual(result["test"]["success_rate"], summary["success_rate"])
        self.assertIsNone(result["criterion"])  # 3 iterations fly nothing
        # The learning rate is annealed over learn.total_iterations from learn.learning_rate.
        lrs = [float(r["learning_rate"]) for r in rows]
        np.testing.assert_allclose(lrs, [3e-4, 2e-4, 1e-4], rtol=1e-5)
        # The same seed repeats the run exactly (apart from the clock).
        _, again = self.run_peer(config)
        rows_again = read_csv(os.path.join(_, "metrics.csv"))
        for a, b in zip(rows, rows_again):
            for clock in ("wall_time_s", "cpu_time_s"):
                a.pop(clock), b.pop(clock)
            self.assertEqual(a, b)


if __name__ == "__main__":
    unittest.main()
