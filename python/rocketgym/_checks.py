"""Argument checks shared by the environments and the agents: integers are range-checked here,
before they reach C, with a clear InvalidArgumentError (a ValueError) or TypeError."""

import operator

import numpy as np

from ._errors import InvalidArgumentError

U64 = 1 << 64


def integer(value, name, lo, hi):
    """Returns value as a Python int in [lo, hi], else raises TypeError or InvalidArgumentError."""
    if isinstance(value, (bool, np.bool_)) or isinstance(value, (float, np.floating)):
        raise TypeError(f"{name} must be an integer, not {type(value).__name__}")
    try:
        v = operator.index(value)
    except TypeError:
        raise TypeError(f"{name} must be an integer, not {type(value).__name__}") from None
    if not lo <= v <= hi:
        raise InvalidArgumentError(f"{name} must be in [{lo}, {hi}], got {v}")
    return v


def seed(value, name="seed"):
    """A seed: an integer in [0, 2**64)."""
    return integer(value, name, 0, U64 - 1)


def entropy_seed():
    """A 64-bit seed drawn from the operating system's entropy."""
    return int(np.random.SeedSequence().entropy) & (U64 - 1)
