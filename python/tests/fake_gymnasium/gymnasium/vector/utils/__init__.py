import numpy as np

from ...spaces import Box, Discrete, MultiDiscrete


def batch_space(space, n=1):
    if isinstance(space, Discrete):
        return MultiDiscrete(np.full((n,), space.n, dtype=space.dtype), dtype=space.dtype)
    reps = (n,) + (1,) * len(space.shape)
    return Box(np.tile(space.low, reps), np.tile(space.high, reps), dtype=space.dtype)
