"""rocketgym: a randomized 6-DOF rocket take-off environment (Python bindings over ctypes).

    import rocketgym
    env = rocketgym.RocketTakeoffEnv()            # Gymnasium Env contract
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

    envs = rocketgym.VectorEnv(1024)              # the C vector API, next-step autoreset

The shared library is found through ROCKETGYM_LIBRARY, next to the package, or in the source
tree's build/lib (see rocketgym._lib); it is loaded on first use. With Gymnasium installed the
environment subclasses gymnasium.Env and is registered as "RocketTakeoff-v0".
"""

from ._errors import (
    ConfigError,
    InvalidActionError,
    InvalidArgumentError,
    LibraryError,
    RocketGymError,
    StateError,
)
from ._lib import library_path, library_version
from ._model import Model
from ._version import __version__
from ._compat import HAVE_GYMNASIUM
from .agents import Policy, baseline_policy, eval_seed, evaluate, has_agents, load_policy, save_linear_policy
from .env import RocketTakeoffEnv
from .vector import VectorEnv

ENV_ID = "RocketTakeoff-v0"

__all__ = [
    "__version__",
    "RocketTakeoffEnv",
    "VectorEnv",
    "Model",
    "Policy",
    "load_policy",
    "baseline_policy",
    "evaluate",
    "eval_seed",
    "save_linear_policy",
    "has_agents",
    "library_path",
    "library_version",
    "RocketGymError",
    "ConfigError",
    "InvalidActionError",
    "InvalidArgumentError",
    "StateError",
    "LibraryError",
    "HAVE_GYMNASIUM",
    "ENV_ID",
]


def _register():
    import gymnasium

    if ENV_ID in gymnasium.registry:
        return
    kwargs = dict(id=ENV_ID, entry_point="rocketgym.env:RocketTakeoffEnv")
    try:
        gymnasium.register(**kwargs, vector_entry_point="rocketgym.vector:VectorEnv")
    except TypeError:  # Gymnasium < 1.0 has no vector entry points
        gymnasium.register(**kwargs)


if HAVE_GYMNASIUM:
    _register()
