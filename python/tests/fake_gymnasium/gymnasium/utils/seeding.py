from ..spaces import np_random  # noqa: F401
