"""truav.load_policy, Policy.mean and Policy.sample: the round trip against truav-eval's actions
on recorded observations (within 1e-6), a learner checkpoint's policy against the actions its
build recorded, sampling, and every refused input."""
import math
import os
import unittest

import numpy as np

import truav
from support import DEFAULT, POLICY, ROOT, read_csv, temp_dir, truav_eval

CHECKPOINT = os.path.join(ROOT, "tests", "data", "compat", "v1", "run", "checkpoint.bin")
CHECKPOINT_ACTIONS = os.path.join(ROOT, "tests", "data", "compat", "v1", "checkpoint_actions.txt")


class RoundTripTest(unittest.TestCase):
    def test_mean_is_truav_evals_action_on_the_recorded_observations(self):
        # truav-eval flies the policy's means on episodes 0..3 of seed 3 and writes every action;
        # the Python env flies the same starts, recording each observation, and the Python
        # policy's mean of it must be the action truav-eval took there (steps.csv has 6
        # significant digits: within 5e-7 for actions in [-1, 1]).
        episodes, seed = 4, 3
        out = truav_eval(os.path.join(temp_dir(self), "eval"), "--policy", POLICY, "--config",
                         DEFAULT, "--episodes", str(episodes), "--seed", str(seed),
                         "--csv-episodes", str(episodes))
        rows = {(int(r["episode"]), int(r["step"])): [float(r[f"a{m}"]) for m in range(1, 5)]
                for r in read_csv(os.path.join(out, "steps.csv"))}
        policy = truav.load_policy(POLICY)
        env = truav.VectorEnv(DEFAULT, episodes, seed=seed)
        obs, info = env.reset()
        alive = np.ones(episodes, bool)
        compared = 0
        for step in range(1, env.max_episode_steps + 1):
            actions = policy.mean(obs)
            for i in np.flatnonzero(alive):
                expected = rows.pop((i, step))
                np.testing.assert_allclose(actions[i], expected, rtol=0, atol=1e-6,
                                           err_msg=f"episode {i} step {step}")
                compared += 1
            obs, _, terminated, truncated, _ = env.step(actions)
            alive &= ~(terminated | truncated)
            if not alive.any():
                break
        self.assertEqual(rows, {})  # every step truav-eval flew was compared
        self.assertGreater(compared, 400)

    def test_a_learner_checkpoints_policy_gives_the_recorded_actions(self):
        policy = truav.load_policy(CHECKPOINT)
        pairs = []
        with open(CHECKPOINT_ACTIONS) as f:
            for line in f:
                if line.startswith("#") or not line.strip():
                    continue
                obs, act = line.split("|")
                pairs.append(([float(x) for x in obs.split()], [float(x) for x in act.split()]))
        obs = np.array([p[0] for p in pairs])
        expected = np.array([p[1] for p in pairs])
        np.testing.assert_allclose(policy.mean(obs), expected, rtol=0, atol=1e-6)
        np.testing.assert_allclose(policy.mean(obs[2]), expected[2], rtol=0, atol=1e-6)
        self.assertEqual(policy.hidden_sizes, [32, 32])
        self.assertEqual(policy.version, 6)

    def test_batched_and_single_means_agree(self):
        policy = truav.load_policy(POLICY)
        obs, _ = truav.VectorEnv(DEFAULT, 9, seed=1).reset()
        batched = policy.mean(obs)
        self.assertEqual((batched.shape, batched.dtype), ((9, 4), np.float64))
        for k in range(9):
            np.testing.assert_allclose(policy.mean(obs[k]), batched[k], rtol=0, atol=1e-6)
        self.assertTrue(np.all(np.abs(batched) <= 1.0))
        np.testing.assert_array_equal(policy.mean(obs.astype(np.float32)),
                                      policy.mean(obs.astype(np.float32).astype(np.float64)))


class SampleTest(unittest.TestCase):
    def test_sampling_is_seeded_and_spread_by_the_log_std(self):
        policy = truav.load_policy(POLICY)
        obs, _ = truav.VectorEnv(DEFAULT, 1, seed=2).reset()
        many = np.repeat(obs, 20000, axis=0)
        a, logp = policy.sample(many, truav.Rng(5))
        b, _ = policy.sample(many, truav.Rng(5))
        c, _ = policy.sample(many, truav.Rng(6))
        np.testing.assert_array_equal(a, b)
        self.assertFalse(np.array_equal(a, c))
        self.assertEqual((a.shape, logp.shape), ((20000, 4), (20000,)))
        std = np.exp(policy.log_std)
        np.testing.assert_allclose(a.std(axis=0), std, rtol=0.05)
        # Where the mean is inside (-1, 1), the sample mean is the policy's mean (it is clipped
        # only outside).
        mean = policy.mean(obs)[0]
        inside = np.abs(mean) < 1
        self.assertTrue(inside.any())
        np.testing.assert_allclose(a.mean(axis=0)[inside], mean[inside],
                                   rtol=0, atol=5 * std.max() / math.sqrt(20000))
        # log-densities of a diagonal Gaussian around the unclipped mean.
        mu = a.mean(axis=0)
        z = (a[:5] - mu) / std
        expected = -0.5 * (z ** 2).sum(1) - np.log(std).sum() - 2 * math.log(2 * math.pi)
        np.testing.assert_allclose(logp[:5], expected, atol=0.05)
        single, lp = policy.sample(obs[0], truav.Rng(1))
        self.assertEqual(single.shape, (4,))
        self.assertIsInstance(lp, float)


class RefusedInputTest(unittest.TestCase):
    def test_bad_files(self):
        with self.assertRaisesRegex(FileNotFoundError, "load_policy: .*absent.bin"):
            truav.load_policy(os.path.join(temp_dir(self), "absent.bin"))
        garbage = os.path.join(temp_dir(self), "garbage.bin")
        with open(garbage, "wb") as f:
            f.write(b"\x00not a policy\xff" * 10)
        with self.assertRaisesRegex(ValueError, "load_policy: .*garbage.bin"):
            truav.load_policy(garbage)
        truncated = os.path.join(temp_dir(self), "truncated.bin")
        with open(POLICY, "rb") as f, open(truncated, "wb") as g:
            g.write(f.read()[:-40])
        with self.assertRaisesRegex(ValueError, "load_policy: .*truncated.bin"):
            truav.load_policy(truncated)
        with self.assertRaisesRegex(ValueError, "load_policy: .*default.pbtxt"):
            truav.load_policy(DEFAULT)

    def test_bad_observations(self):
        policy = truav.load_policy(POLICY)
        for shape in ((3, 11), (11,), (2, 3, 12), ()):
            with self.assertRaisesRegex(ValueError, "obs have shape"):
                policy.mean(np.zeros(shape))
        with self.assertRaisesRegex(TypeError, "dtype int64"):
            policy.mean(np.zeros((2, 12), np.int64))
        obs = np.zeros((2, 12))
        obs[1, 7] = np.nan
        with self.assertRaisesRegex(ValueError, "obs\\[1, 7\\] is not finite"):
            policy.mean(obs)
        with self.assertRaisesRegex(ValueError, "obs\\[1, 7\\] is not finite"):
            policy.sample(obs, truav.Rng(0))
        with self.assertRaises(TypeError):
            policy.sample(np.zeros((2, 12)), np.random.default_rng(0))
        with self.assertRaisesRegex(ValueError, "Rng: seed: must be >= 0"):
            truav.Rng(-1)


if __name__ == "__main__":
    unittest.main()
