"""truav.evaluate: truav-eval's summary for a loaded policy, "pid" and a Python callable, the
config as a path or as text, and every refused input."""
import json
import os
import unittest

import numpy as np

import truav
from support import DEFAULT, PAPER, POLICY, temp_dir, truav_eval

# What differs between two runs of the same evaluation.
RUN_FIELDS = {"wall_time_s", "episodes_per_s", "config_path"}


def cli_summary(test, *flags):
    out = truav_eval(os.path.join(temp_dir(test), "eval"), "--csv-episodes", "0", *flags)
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


class EvaluateTest(unittest.TestCase):
    def assert_same_results(self, a, b, skip=()):
        keys = set(a) | set(b)
        for k in sorted(keys - RUN_FIELDS - set(skip)):
            self.assertEqual(a.get(k), b.get(k), k)

    def test_pid_is_truav_evals(self):
        got = truav.evaluate("pid", PAPER, episodes=60, seed=4)
        self.assert_same_results(got, cli_summary(self, "--controller", "pid", "--config", PAPER,
                                                  "--episodes", "60", "--seed", "4"))
        self.assertEqual(got["controller"], "pid")
        self.assertEqual(got["episodes"], 60)

    def test_a_loaded_policy_is_truav_evals(self):
        policy = truav.load_policy(POLICY)
        got = truav.evaluate(policy, DEFAULT, episodes=50, seed=2)
        self.assert_same_results(got, cli_summary(self, "--policy", POLICY, "--config", DEFAULT,
                                                  "--episodes", "50", "--seed", "2"))
        self.assertGreater(got["success_rate"], 0.8)  # the committed policy flies
        # Another batch: the same episodes (the network's float rounding may differ in the last
        # digits of the statistics, not in the outcomes).
        other = truav.evaluate(policy, DEFAULT, episodes=50, seed=2, batch=7)
        for k in ("successes", "terminated", "failed_attitude", "failed_altitude"):
            self.assertEqual(other[k], got[k], k)

    def test_a_callable_flies_as_the_policy_it_calls(self):
        policy = truav.load_policy(POLICY)
        calls = []

        def controller(obs):
            calls.append(obs.shape)
            return policy.mean(obs)

        got = truav.evaluate(controller, DEFAULT, episodes=30, seed=1, batch=10)
        ref = truav.evaluate(policy, DEFAULT, episodes=30, seed=1, batch=10)
        self.assert_same_results(got, ref, skip={"controller"})
        self.assertEqual(got["controller"], "python")
        self.assertEqual(calls[0], (10, 12))
        # Doing nothing (zero throttle commands around the middle) is not flying.
        idle = truav.evaluate(lambda obs: np.full((obs.shape[0], 4), -1.0), PAPER, episodes=10)
        self.assertEqual(idle["successes"], 0)
        self.assertEqual(idle["terminated"], 10)

    def test_config_text_and_out_directory(self):
        with open(PAPER) as f:
            text = f.read()
        out = os.path.join(temp_dir(self), "kept")
        got = truav.evaluate("pid", text, episodes=20, seed=3, out=out)
        self.assertEqual(got["config_path"], "<config text>")
        self.assert_same_results(got, truav.evaluate("pid", PAPER, episodes=20, seed=3))
        for name in ("summary.json", "finals.csv", "steps_agg.csv", "config.pbtxt"):
            self.assertTrue(os.path.isfile(os.path.join(out, name)), name)


class RefusedInputTest(unittest.TestCase):
    def test_bad_controllers(self):
        with self.assertRaisesRegex(TypeError, "controller must be a loaded policy"):
            truav.evaluate(5, PAPER, episodes=2)
        with self.assertRaisesRegex(ValueError, "unknown controller 'lqr'"):
            truav.evaluate("lqr", PAPER, episodes=2)
        with self.assertRaisesRegex(ValueError, "pass a loaded policy"):
            truav.evaluate("policy", PAPER, episodes=2)

    def test_a_callable_that_fails_or_answers_wrong(self):
        class Boom(Exception):
            pass

        def boom(obs):
            raise Boom("the controller broke")

        with self.assertRaisesRegex(Boom, "the controller broke"):
            truav.evaluate(boom, PAPER, episodes=3)
        with self.assertRaisesRegex(ValueError, "actions have shape \\(3, 3\\), expected \\(3, 4\\)"):
            truav.evaluate(lambda obs: np.zeros((obs.shape[0], 3)), PAPER, episodes=3)
        with self.assertRaisesRegex(ValueError, "actions\\[1, 2\\] is not finite"):
            def nan(obs):
                a = np.zeros((obs.shape[0], 4))
                a[1, 2] = np.nan
                return a
            truav.evaluate(nan, PAPER, episodes=3)
        with self.assertRaisesRegex(TypeError, "floating point array"):
            truav.evaluate(lambda obs: np.zeros((obs.shape[0], 4), np.int32), PAPER, episodes=3)
        with self.assertRaisesRegex(TypeError, "floating point array"):
            truav.evaluate(lambda obs: None, PAPER, episodes=3)

    def test_bad_arguments(self):
        for bad in (0, -1, 2.5, True):
            with self.assertRaisesRegex(ValueError, "episodes must be an int >= 1"):
                truav.evaluate("pid", PAPER, episodes=bad)
        with self.assertRaisesRegex(ValueError, "batch must be an int >= 1"):
            truav.evaluate("pid", PAPER, episodes=2, batch=0)
        with self.assertRaisesRegex(ValueError, "seed: must be >= 0"):
            truav.evaluate("pid", PAPER, episodes=2, seed=-2)
        with self.assertRaisesRegex(FileNotFoundError, "absent.pbtxt"):
            truav.evaluate("pid", "configs/absent.pbtxt", episodes=2)
        with self.assertRaisesRegex(ValueError, "unknown_field"):
            truav.evaluate("pid", "sim { unknown_field: 3 }", episodes=2)
        full = temp_dir(self)
        with open(os.path.join(full, "x"), "w") as f:
            f.write("x")
        with self.assertRaisesRegex(ValueError, "is not empty"):
            truav.evaluate("pid", PAPER, episodes=2, out=full)


if __name__ == "__main__":
    unittest.main()
