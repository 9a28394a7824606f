"""Gymnasium (>= 1.0) when it can be imported, else small stand-ins with the same contract.

Set ROCKETGYM_NO_GYMNASIUM=1 to use the stand-ins even when Gymnasium is installed."""

import os

import numpy as np

HAVE_GYMNASIUM = False
if os.environ.get("ROCKETGYM_NO_GYMNASIUM", "") in ("", "0"):
    try:
        import gymnasium as _gym
        import gymnasium.vector as _gym_vector
        from gymnasium import spaces as _gym_spaces
        from gymnasium.utils import seeding as _seeding
        from gymnasium.vector.utils import batch_space as _batch_space

        # Gymnasium 1.0 changed the vector API (no step_async/step_wait); older ones are not used.
        HAVE_GYMNASIUM = int(_gym.__version__.split(".")[0]) >= 1
    except (ImportError, ValueError):
        pass

if HAVE_GYMNASIUM:
    EnvBase = _gym.Env
    VectorEnvBase = _gym_vector.VectorEnv
    Discrete, Box, MultiDiscrete = _gym_spaces.Discrete, _gym_spaces.Box, _gym_spaces.MultiDiscrete
    np_random = _seeding.np_random
    batch_space = _batch_space
    _mode = getattr(_gym_vector, "AutoresetMode", None)
    AUTORESET_NEXT_STEP = _mode.NEXT_STEP if _mode is not None else "NextStep"
else:
    from .spaces import Box, Discrete, MultiDiscrete, np_random

    AUTORESET_NEXT_STEP = "NextStep"

    def batch_space(space, n):
        """gymnasium.vector.utils.batch_space for Box and Discrete."""
        if isinstance(space, Discrete):
            return MultiDiscrete(np.full((n,), space.n, dtype=space.dtype), dtype=space.dtype)
        if isinstance(space, Box):
            reps = (n,) + (1,) * len(space.shape)
            return Box(np.tile(space.low, reps), np.tile(space.high, reps), dtype=space.dtype)
        raise TypeError(f"cannot batch {space!r}")

    class _Seeded:
        _np_random = None
        _np_random_seed = None

        @property
        def np_random(self):
            if self._np_random is None:
                self._np_random, self._np_random_seed = np_random()
            return self._np_random

        @np_random.setter
        def np_random(self, value):
            self._np_random = value
            self._np_random_seed = -1

        @property
        def np_random_seed(self):
            if self._np_random_seed is None:
                self._np_random, self._np_random_seed = np_random()
            return self._np_random_seed

        @property
        def unwrapped(self):
            return self

    class EnvBase(_Seeded):
        """gymnasium.Env's contract, without Gymnasium."""

        metadata = {"render_modes": []}
        render_mode = None
        spec = None

        def reset(self, *, seed=None, options=None):
            if seed is not None:
                self._np_random, self._np_random_seed = np_random(seed)

        def render(self):
            raise NotImplementedError

        def close(self):
            pass

        def __enter__(self):
            return self

        def __exit__(self, *args):
            self.close()
            return False

        def __str__(self):
            return f"<{type(self).__name__} instance>"

    class VectorEnvBase(_Seeded):
        """gymnasium.vector.VectorEnv's contract, without Gymnasium."""

        metadata = {}
        spec = None
        render_mode = None
        closed = False

        def reset(self, *, seed=None, options=None):
            if seed is not None:
                self._np_random, self._np_random_seed = np_random(seed)

        def render(self):
            raise NotImplementedError(f"{self} render function is not implemented.")

        def close(self, **kwargs):
            if self.closed:
                return
            self.close_extras(**kwargs)
            self.closed = True

        def close_extras(self, **kwargs):
            pass

        def __enter__(self):
            return self

        def __exit__(self, *args):
            self.close()
            return False

        def __del__(self):
            if not getattr(self, "closed", True):
                self.close()

        def __repr__(self):
            return f"{type(self).__name__}(num_envs={self.num_envs})"
