"""The spaces of truav.VectorEnv: Gymnasium's Box where gymnasium is importable, else a small
Box with the same constructor and the attributes a training loop reads (low, high, shape, dtype,
sample, contains). gymnasium is not a dependency of truav.

AUTORESET_SAME_STEP is gymnasium.vector.AutoresetMode.SAME_STEP where that exists (Gymnasium
1.1 and later), else its value, the string "SameStep".
"""
import numpy as np

try:
    from gymnasium.spaces import Box  # noqa: F401  (re-exported)
except ImportError:

    class Box:
        """A box [low, high]^shape of dtype, as gymnasium.spaces.Box(low, high, shape, dtype)."""

        def __init__(self, low, high, shape=None, dtype=np.float64, seed=None):
            self.dtype = np.dtype(dtype)
            if shape is None:
                shape = np.shape(low)
            self.shape = tuple(int(s) for s in shape)
            self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), self.shape).copy()
            self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), self.shape).copy()
            self._rng = np.random.default_rng(seed)

        def seed(self, seed=None):
            self._rng = np.random.default_rng(seed)
            return [seed]

        def sample(self):
            """Uniform where bounded on both sides, standard normal where unbounded."""
            bounded = np.isfinite(self.low) & np.isfinite(self.high)
            x = self._rng.standard_normal(self.shape)
            u = self._rng.uniform(np.where(bounded, self.low, 0), np.where(bounded, self.high, 1))
            return np.where(bounded, u, x).astype(self.dtype)

        def contains(self, x):
            x = np.asarray(x)
            return (x.shape == self.shape and np.can_cast(x.dtype, self.dtype)
                    and bool(np.all(x >= self.low)) and bool(np.all(x <= self.high)))

        __contains__ = contains

        def __repr__(self):
            return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"

        def __eq__(self, other):
            return (isinstance(other, Box) and self.shape == other.shape and self.dtype == other.dtype
                    and np.array_equal(self.low, other.low) and np.array_equal(self.high, other.high))

try:
    from gymnasium.vector import AutoresetMode
    AUTORESET_SAME_STEP = AutoresetMode.SAME_STEP
except ImportError:
    AUTORESET_SAME_STEP = "SameStep"
