"""The spaces: Gymnasium's Box when Gymnasium is installed, else a small class with the same protocol."""
import numpy as np

try:
    from gymnasium.spaces import Box
except ImportError:

    class Box:
        """A box in R^n (Gymnasium's Box protocol: low, high, shape, dtype, sample, contains, seed)."""

        def __init__(self, low, high, shape=None, dtype=np.float32, seed=None):
            self.dtype = np.dtype(dtype)
            if shape is None:
                shape = np.shape(low) if np.ndim(low) else np.shape(high)
            self.shape = tuple(shape)
            self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), self.shape).copy()
            self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), self.shape).copy()
            self._rng = np.random.default_rng(seed)

        def seed(self, seed=None):
            self._rng = np.random.default_rng(seed)
            return [seed]

        def sample(self):
            """Uniform where both bounds are finite, normal where neither is (as Gymnasium's Box)."""
            low = np.where(np.isfinite(self.low), self.low, -np.inf)
            high = np.where(np.isfinite(self.high), self.high, np.inf)
            bounded = np.isfinite(low) & np.isfinite(high)
            out = np.where(bounded, self._rng.uniform(np.where(bounded, low, 0), np.where(bounded, high, 1)),
                           self._rng.normal(size=self.shape))
            return out.astype(self.dtype)

        def contains(self, x):
            x = np.asarray(x)
            return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

        __contains__ = contains

        def __repr__(self):
            return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"
