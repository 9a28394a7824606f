"""A tiny stand-in for Gymnasium 1.x, only for test_gymnasium.py: it has the names rocketgym uses
(Env, spaces, utils.seeding, vector.VectorEnv, vector.AutoresetMode, vector.utils.batch_space,
register, registry) so the bindings' Gymnasium path runs where Gymnasium is not installed."""

__version__ = "1.1.0-fake"

from . import spaces, utils, vector  # noqa: E402,F401
from .utils import seeding  # noqa: E402

registry = {}


class EnvSpec:
    def __init__(self, id, entry_point, vector_entry_point=None, kwargs=None):
        self.id, self.entry_point, self.vector_entry_point, self.kwargs = id, entry_point, vector_entry_point, kwargs


def register(id, entry_point=None, vector_entry_point=None, kwargs=None, **_):
    registry[id] = EnvSpec(id, entry_point, vector_entry_point, kwargs)


class Env:
    metadata = {"render_modes": []}
    render_mode = None
    spec = None
    _np_random = None
    _np_random_seed = None

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            self._np_random, self._np_random_seed = seeding.np_random(seed)

    @property
    def np_random(self):
        if self._np_random is None:
            self._np_random, self._np_random_seed = seeding.np_random()
        return self._np_random

    @property
    def np_random_seed(self):
        if self._np_random_seed is None:
            self._np_random, self._np_random_seed = seeding.np_random()
        return self._np_random_seed

    def close(self):
        pass

    def __enter__(self):
        return self

    def __exit__(self, *args):
        self.close()
        return False
