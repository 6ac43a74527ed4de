"""truav.VectorEnv and truav.PidController: the Gymnasium vector API's shapes and dtypes, reset
and step with same-step autoreset, determinism by seed, agreement with truav-eval on the same
starts, every refused input, and the GIL released while the batch steps."""
import math
import os
import sys
import threading
import time
import unittest

import numpy as np

import truav
from support import PAPER, read_csv, temp_dir, truav_eval

HOVERISH = 0.6  # a throttle a little below hover: episodes sink, crash and reset


class ApiTest(unittest.TestCase):
    def test_shapes_dtypes_and_spaces(self):
        env = truav.VectorEnv(PAPER, 5, seed=3)
        self.assertEqual(env.num_envs, 5)
        self.assertEqual(env.max_episode_steps, 200)
        self.assertEqual(env.single_observation_space.shape, (12,))
        self.assertEqual(env.single_action_space.shape, (4,))
        self.assertEqual(env.observation_space.shape, (5, 12))
        self.assertEqual(env.action_space.shape, (5, 4))
        np.testing.assert_array_equal(env.single_action_space.low, -np.ones(4))
        np.testing.assert_array_equal(env.single_action_space.high, np.ones(4))
        mode = env.metadata["autoreset_mode"]
        self.assertEqual(getattr(mode, "value", mode), "SameStep")
        obs, info = env.reset()
        self.assertEqual((obs.shape, obs.dtype), ((5, 12), np.float64))
        np.testing.assert_array_equal(info["episode_id"], np.arange(5))
        self.assertEqual(info["seed"], 3)
        out = env.step(np.zeros((5, 4)))
        self.assertEqual(len(out), 5)
        obs, reward, terminated, truncated, info = out
        self.assertEqual((obs.shape, obs.dtype), ((5, 12), np.float64))
        self.assertEqual((reward.shape, reward.dtype), ((5,), np.float64))
        self.assertEqual((terminated.shape, terminated.dtype), ((5,), np.bool_))
        self.assertEqual((truncated.shape, truncated.dtype), ((5,), np.bool_))
        self.assertEqual(info["final_obs"].shape, (5, 12))
        self.assertEqual(info["_final_obs"].dtype, np.bool_)
        self.assertTrue(np.all(np.isfinite(reward)))
        env.close()
        self.assertTrue(env.closed)

    def test_the_first_observation_is_the_initial_state(self):
        # Table 2's ranges: |y| <= 1, |z - 5| <= 1, attitude within 30 deg, tilt 0.
        obs, _ = truav.VectorEnv(PAPER, 64, seed=0).reset()
        self.assertTrue(np.all(np.abs(obs[:, 0]) <= 1.0))
        self.assertTrue(np.all(np.abs(obs[:, 1] - 5.0) <= 1.0))
        self.assertTrue(np.all(np.abs(obs[:, 5:8]) <= math.radians(30) + 1e-12))
        np.testing.assert_array_equal(obs[:, 11], 0.0)
        self.assertGreater(np.ptp(obs[:, 0]), 1.0)  # drawn, not all alike

    def test_the_returned_arrays_are_the_callers(self):
        env = truav.VectorEnv(PAPER, 4, seed=1)
        first, _ = env.reset()
        kept = first.copy()
        env.step(np.zeros((4, 4)))
        np.testing.assert_array_equal(first, kept)  # not a view the next step overwrites
        first[:] = 99.0
        obs, *_ = env.step(np.zeros((4, 4)))
        self.assertLess(np.abs(obs).max(), 99.0)

    def test_config_as_text(self):
        with open(PAPER) as f:
            text = f.read()
        a, _ = truav.VectorEnv(text, 8, seed=2).reset()
        b, _ = truav.VectorEnv(PAPER, 8, seed=2).reset()
        np.testing.assert_array_equal(a, b)


class DeterminismTest(unittest.TestCase):
    def rollout(self, env, steps, seed=None):
        obs, _ = env.reset(seed=seed)
        trace = [obs]
        a = np.full((env.num_envs, 4), HOVERISH)
        for _ in range(steps):
            obs, r, te, tr, _ = env.step(a)
            trace += [obs, r, te, tr]
        return trace

    def assert_same(self, x, y):
        self.assertEqual(len(x), len(y))
        for a, b in zip(x, y):
            np.testing.assert_array_equal(a, b)

    def test_same_seed_same_episodes_other_seed_others(self):
        a = self.rollout(truav.VectorEnv(PAPER, 6, seed=11), 150)
        b = self.rollout(truav.VectorEnv(PAPER, 6, seed=11), 150)
        self.assert_same(a, b)
        c = self.rollout(truav.VectorEnv(PAPER, 6, seed=12), 1)
        self.assertFalse(np.array_equal(a[0], c[0]))

    def test_reset_with_a_seed_restarts_its_episodes(self):
        env = truav.VectorEnv(PAPER, 6, seed=0)
        a = self.rollout(env, 80, seed=11)
        b = self.rollout(env, 80, seed=11)
        self.assert_same(a, b)
        self.assert_same(a, self.rollout(truav.VectorEnv(PAPER, 6, seed=11), 80))
        self.assertEqual(env.seed, 11)

    def test_reset_without_a_seed_draws_new_starts_each_time(self):
        env = truav.VectorEnv(PAPER, 6, seed=5)
        first, _ = env.reset()
        np.testing.assert_array_equal(first, truav.VectorEnv(PAPER, 6, seed=99).reset(seed=5)[0])
        second, info = env.reset()
        third, _ = env.reset()
        self.assertFalse(np.array_equal(first, second))
        self.assertFalse(np.array_equal(second, third))
        self.assertNotEqual(info["seed"], 5)
        # ... and the sequence is a function of the seed.
        again = truav.VectorEnv(PAPER, 6, seed=5)
        again.reset()
        np.testing.assert_array_equal(again.reset()[0], second)


class AutoresetTest(unittest.TestCase):
    def test_same_step_autoreset_continues_the_episode_ids(self):
        n = 8
        env = truav.VectorEnv(PAPER, n, seed=4)
        obs, info = env.reset()
        ids = info["episode_id"].copy()
        steps = np.zeros(n, int)
        next_id, finished = n, 0
        firsts = truav.VectorEnv(PAPER, 64, seed=4).reset()[0]  # episode k's first observation
        a = np.full((n, 4), HOVERISH)
        for _ in range(400):
            obs, reward, terminated, truncated, info = env.step(a)
            steps += 1
            done = terminated | truncated
            np.testing.assert_array_equal(info["_final_obs"], done)
            np.testing.assert_array_equal(info["final_episode_id"][done], ids[done])
            np.testing.assert_array_equal(info["final_obs"][~done], 0.0)
            self.assertFalse(np.any(terminated & truncated))
            for i in np.flatnonzero(done):
                # The new episode takes the next id (instance order within a step) and its
                # first observation is that episode's start; the old one's last is in info.
                self.assertEqual(info["episode_id"][i], next_id)
                if next_id < 64:
                    np.testing.assert_array_equal(obs[i], firsts[next_id])
                self.assertFalse(np.array_equal(info["final_obs"][i], obs[i]))
                self.assertLessEqual(steps[i], env.max_episode_steps)
                self.assertEqual(truncated[i], steps[i] == env.max_episode_steps)
                next_id += 1
                finished += 1
                steps[i] = 0
            not_done = ~done
            np.testing.assert_array_equal(info["episode_id"][not_done], ids[not_done])
            ids = info["episode_id"].copy()
        self.assertGreater(finished, n)  # several episodes ended on every instance

    def test_pid_flies_to_truncation(self):
        env = truav.VectorEnv(PAPER, 8, seed=0)
        pid = truav.PidController(env)
        env.reset()
        truncated_seen = False
        for t in range(200):
            obs, r, te, tr, info = env.step(pid.act())
            if t < 199:
                self.assertFalse(tr.any())
        truncated_seen = tr.any()
        self.assertTrue(truncated_seen)  # PID survives most starts to max_episode_steps
        # The tilt reached its end and the final speed is near cruise.
        done = info["_final_obs"]
        self.assertTrue(np.allclose(info["final_obs"][done & tr, 11], math.pi / 2, atol=0.05))


class TruavEvalAgreementTest(unittest.TestCase):
    """The Python env driven by PID reaches the finals truav-eval --controller pid writes."""

    def test_same_finals_on_the_same_starts(self):
        episodes, seed = 40, 9
        out = truav_eval(os.path.join(temp_dir(self), "eval"), "--controller", "pid", "--config",
                         PAPER, "--episodes", str(episodes), "--seed", str(seed),
                         "--csv-episodes", "0")
        finals = {int(r["episode"]): r for r in read_csv(os.path.join(out, "finals.csv"))}
        self.assertEqual(len(finals), episodes)

        n = 16  # another batch than truav-eval's: episodes do not depend on the instance
        env = truav.VectorEnv(PAPER, n, seed=seed)
        pid = truav.PidController(env)
        env.reset()
        steps = np.zeros(n, int)
        got = {}
        while len(got) < episodes:
            obs, r, terminated, truncated, info = env.step(pid.act())
            steps += 1
            for i in np.flatnonzero(info["_final_obs"]):
                k = int(info["final_episode_id"][i])
                if k < episodes:
                    got[k] = (info["final_obs"][i].copy(), int(steps[i]), bool(terminated[i]))
                steps[i] = 0
        crashes = 0
        for k, (final, length, terminated) in got.items():
            row = finals[k]
            self.assertEqual(length, int(row["steps"]), f"episode {k}")
            self.assertEqual(terminated, row["survived"] == "0", f"episode {k}")
            crashes += terminated
            for col, value in (("roll_deg", math.degrees(final[5])),
                               ("pitch_deg", math.degrees(final[6])),
                               ("yaw_deg", math.degrees(final[7])),
                               ("y_m", final[0]), ("z_m", final[1])):
                # finals.csv has 6 significant digits.
                self.assertAlmostEqual(value, float(row[col]), delta=1e-5 * abs(value) + 1e-9,
                                       msg=f"episode {k} {col}")
        self.assertGreater(len(got) - crashes, 0)


class RefusedInputTest(unittest.TestCase):
    def setUp(self):
        self.env = truav.VectorEnv(PAPER, 3, seed=0)

    def test_bad_configs(self):
        with self.assertRaisesRegex(FileNotFoundError, "no such file 'configs/absent.pbtxt'"):
            truav.VectorEnv("configs/absent.pbtxt", 2)
        with self.assertRaisesRegex(ValueError, "unknown_field"):
            truav.VectorEnv("sim { unknown_field: 1 }", 2)
        with self.assertRaisesRegex(ValueError, "sim"):
            truav.VectorEnv("learn { }", 2)  # no sim section
        with open(PAPER) as f:
            text = f.read().replace("mass_kg: 2.0", "mass_kg: -1")
        with self.assertRaisesRegex(ValueError, "mass_kg"):
            truav.VectorEnv(text, 2)
        with self.assertRaisesRegex(ValueError, "empty"):
            truav.VectorEnv("", 2)

    def test_bad_sizes_and_seeds(self):
        for n in (0, -3):
            with self.assertRaisesRegex(ValueError, "num_envs must be in"):
                truav.VectorEnv(PAPER, n)
        with self.assertRaisesRegex(ValueError, "seed: must be >= 0"):
            truav.VectorEnv(PAPER, 2, seed=-1)
        with self.assertRaisesRegex(TypeError, "seed: must be an int"):
            truav.VectorEnv(PAPER, 2, seed=1.5)
        with self.assertRaisesRegex(ValueError, "seed: must be < 2\\*\\*64"):
            self.env.reset(seed=2 ** 64)
        with self.assertRaisesRegex(TypeError, "seed: must be an int"):
            self.env.reset(seed=True)
        with self.assertRaisesRegex(ValueError, "options are not supported"):
            self.env.reset(options={"reset_mask": np.ones(3, bool)})

    def test_step_before_reset_and_after_close(self):
        with self.assertRaisesRegex(RuntimeError, "call reset\\(\\) first"):
            self.env.step(np.zeros((3, 4)))
        with self.assertRaisesRegex(RuntimeError, "call reset\\(\\) first"):
            truav.PidController(self.env).act()
        self.env.reset()
        self.env.close()
        with self.assertRaisesRegex(RuntimeError, "closed"):
            self.env.step(np.zeros((3, 4)))
        with self.assertRaisesRegex(RuntimeError, "closed"):
            self.env.reset()

    def test_bad_actions(self):
        self.env.reset()
        for shape in ((3, 3), (2, 4), (12,), (3, 4, 1)):
            with self.assertRaisesRegex(ValueError, "shape \\(.*\\), expected \\(3, 4\\)"):
                self.env.step(np.zeros(shape))
        for dtype in (np.int64, np.bool_, np.complex128, np.float16):
            with self.assertRaisesRegex(TypeError, "dtype"):
                self.env.step(np.zeros((3, 4), dtype))
        with self.assertRaisesRegex(TypeError, "dtype"):
            self.env.step([["a"] * 4] * 3)
        with self.assertRaisesRegex(TypeError, "dtype object"):
            self.env.step(object())
        for bad, word in ((np.nan, "nan"), (np.inf, "infinite"), (-np.inf, "infinite")):
            a = np.zeros((3, 4))
            a[2, 1] = bad
            with self.assertRaisesRegex(ValueError, f"actions\\[2, 1\\] is {word}"):
                self.env.step(a)
        # Refused actions leave the env where it was: the next good step is the first one.
        obs, *_ = self.env.step(np.zeros((3, 4)))
        ref = truav.VectorEnv(PAPER, 3, seed=0)
        ref.reset()
        np.testing.assert_array_equal(obs, ref.step(np.zeros((3, 4)))[0])

    def test_accepted_action_layouts_step_alike(self):
        a = np.linspace(-1, 1, 12).reshape(3, 4)
        ref = first_step(a)
        np.testing.assert_array_equal(first_step(np.asfortranarray(a)), ref)
        np.testing.assert_array_equal(first_step(a.tolist()), ref)
        # float32 is converted (with its rounding); values outside [-1, 1] are clipped.
        a32 = a.astype(np.float32)
        np.testing.assert_array_equal(first_step(a32), first_step(a32.astype(np.float64)))
        np.testing.assert_array_equal(first_step(a * 5), first_step(np.clip(a * 5, -1, 1)))
        self.assertFalse(np.array_equal(first_step(a * 0.5), ref))


def first_step(actions):
    """The observation after one step of 3 instances of seed 0 with `actions`."""
    env = truav.VectorEnv(PAPER, 3, seed=0)
    env.reset()
    return env.step(actions)[0]


class GilTest(unittest.TestCase):
    def test_other_threads_run_while_the_batch_steps(self):
        n, steps = 1 << 17, 4
        env = truav.VectorEnv(PAPER, n, seed=0)
        env.reset()
        a = np.full((n, 4), HOVERISH)
        spans = []

        def step():
            for _ in range(steps):
                t0 = time.perf_counter()
                env.step(a)
                spans.append((t0, time.perf_counter()))

        # No forced switches: this thread runs only where the stepping thread lets the GIL go
        # (and it lets it go itself while it sleeps).
        interval = sys.getswitchinterval()
        sys.setswitchinterval(100.0)
        self.addCleanup(sys.setswitchinterval, interval)
        stamps = []
        th = threading.Thread(target=step)
        th.start()
        while th.is_alive():
            stamps.append(time.perf_counter())
            time.sleep(0.0005)
        th.join()
        inside = sum(1 for s in stamps if any(t0 < s < t1 for t0, t1 in spans))
        # GIL held while the batch steps: at most one or two stamps per step (where it is let go
        # for a moment); released: one about every millisecond of every step.
        self.assertGreater(inside, 5 * steps, f"{inside} stamps in steps {spans}")


if __name__ == "__main__":
    unittest.main()
