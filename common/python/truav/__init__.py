"""truav from Python: the tilt-rotor transition simulator as a vector environment, trained
policies, the PID baseline and evaluation, all on truav's C++ code (the native module _truav).

    env = truav.VectorEnv("configs/default.pbtxt", num_envs=256, seed=0)
    obs, info = env.reset()
    obs, reward, terminated, truncated, info = env.step(actions)  # actions (256, 4) in [-1, 1]

    policy = truav.load_policy("runs/<name>/checkpoint.bin")
    summary = truav.evaluate(policy, "configs/default.pbtxt", episodes=1000, seed=0)

docs/python.md has the whole API with examples.
"""
import json
import os
import tempfile

import numpy as np

from truav import _truav
from truav._truav import (ACT_DIM, OBS_DIM, PidController, Policy, Rng, check_config,  # noqa: F401
                          load_policy, set_log_level)
from truav.spaces import AUTORESET_SAME_STEP, Box

__all__ = ["VectorEnv", "PidController", "Policy", "Rng", "load_policy", "evaluate",
           "check_config", "load_config", "set_log_level", "OBS_DIM", "ACT_DIM", "Box"]


class VectorEnv(_truav.VectorEnv):
    __doc__ = _truav.VectorEnv.__doc__ + """
Spaces: single_observation_space Box(-inf, inf, (12,), float64), single_action_space
Box(-1, 1, (4,), float64), observation_space and action_space the same batched over num_envs
(gymnasium.spaces.Box where gymnasium is importable). metadata["autoreset_mode"] is
gymnasium.vector.AutoresetMode.SAME_STEP (or its value "SameStep").
"""
    metadata = {"autoreset_mode": AUTORESET_SAME_STEP}

    def __init__(self, config, num_envs, seed=0):
        super().__init__(_config_arg(config), num_envs, seed)
        self.single_observation_space = Box(-np.inf, np.inf, (OBS_DIM,), np.float64)
        self.single_action_space = Box(-1.0, 1.0, (ACT_DIM,), np.float64)
        self.observation_space = Box(-np.inf, np.inf, (num_envs, OBS_DIM), np.float64)
        self.action_space = Box(-1.0, 1.0, (num_envs, ACT_DIM), np.float64)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


def _config_arg(config):
    return os.fspath(config) if isinstance(config, os.PathLike) else config


def _positive_int(value, name):
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ValueError(f"evaluate: {name} must be an int >= 1 (got {value!r})")
    return int(value)


def load_config(config):
    """The config (a file's path, its base chain resolved, or its text), validated and with its
    defaults filled, as a dict of its fields (the .proto field names; 64-bit integers as strings,
    as JSON writes them). Bad input raises as VectorEnv does."""
    return json.loads(_truav._config_json(_config_arg(config)))


def evaluate(controller, config, episodes=1000, seed=0, batch=64, out=None):
    """Evaluates `controller` as truav-eval does and returns what its summary.json holds (a dict).

    controller: a loaded policy (load_policy; its means, as truav-eval --policy flies it), "pid"
    or "mpc" (truav-eval --controller), or any callable obs -> actions (obs float64 (n, 12), its
    result of shape (n, 4), finite, clipped to [-1, 1]; an exception it raises ends the
    evaluation). config: a config file's path or its text. Episodes 0 .. episodes-1 of `seed`,
    `batch` at a time (results do not depend on it). out: a directory (absent or empty) that keeps
    truav-eval's files (summary.json, finals.csv, steps_agg.csv, config.pbtxt); by default they go
    to a temporary directory that is removed. Bad input raises ValueError, TypeError or
    FileNotFoundError naming it.
    """
    episodes = _positive_int(episodes, "episodes")
    batch = _positive_int(batch, "batch")
    config = _config_arg(config)
    text = isinstance(config, str) and _truav.is_config_text(config)
    with tempfile.TemporaryDirectory(prefix="truav-evaluate-") as tmp:
        path = config
        if text:
            check_config(config)
            path = os.path.join(tmp, "config.pbtxt")
            with open(path, "w") as f:
                f.write(config)
        out_dir = os.path.join(tmp, "out") if out is None else os.fspath(out)
        summary = json.loads(_truav._evaluate(controller, path, episodes, seed, batch, out_dir))
    if text:
        summary["config_path"] = "<config text>"
    return summary
