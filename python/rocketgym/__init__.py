"""rocketgym: a randomized 6-DOF rocket take-off environment, Gymnasium-native, in C.

    import gymnasium, rocketgym
    env = gymnasium.make("RocketTakeoff-v0")       # or rocketgym.RocketTakeoffEnv()
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

    envs = gymnasium.make_vec("RocketTakeoff-v0", num_envs=1024)   # rocketgym.VectorEnv, in C

The C library ships inside the package (rocketgym._core and librocketgym.so.1); the environment
variable ROCKETGYM_LIBRARY may point at another build of librocketgym.so (see rocketgym._lib).
"""

import gymnasium

from ._errors import (
    ConfigError,
    InvalidActionError,
    InvalidArgumentError,
    LibraryError,
    RocketGymError,
    StateError,
)
from ._lib import _core, library_path, library_version
from ._model import Model
from .agents import Policy, baseline_policy, eval_seed, evaluate, load_policy, save_linear_policy
from .env import RocketTakeoffEnv
from .vector import VectorEnv

__version__ = _core.VERSION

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
    "library_path",
    "library_version",
    "RocketGymError",
    "ConfigError",
    "InvalidActionError",
    "InvalidArgumentError",
    "StateError",
    "LibraryError",
    "ENV_ID",
]


def _register():
    if ENV_ID in gymnasium.registry:
        return
    gymnasium.register(
        id=ENV_ID,
        entry_point="rocketgym.env:RocketTakeoffEnv",
        vector_entry_point="rocketgym.vector:VectorEnv",
        # No step limit: each config's episodes truncate themselves at their own horizon (110 steps
        # at most for builtin:takeoff, 150 for builtin:paper); a limit here would hold for one only.
        max_episode_steps=None,
    )


_register()
