"""rocketgym: a randomized 6-DOF rocket take-off environment, Gymnasium-native, in C.

    import gymnasium, rocketgym
    env = gymnasium.make("RocketTakeoff-v0")       # or rocketgym.RocketTakeoffEnv()
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

    envs = gymnasium.make_vec("RocketTakeoff-v0", num_envs=1024)   # rocketgym.VectorEnv, in C

    env = gymnasium.make("RocketTakeoffContinuous-v0")   # a float32 Box of duty cycles (SAC, TD3, PPO)

The C library ships inside the package (rocketgym._core and librocketgym.so.1); the environment
variable ROCKETGYM_LIBRARY may point at another build of librocketgym.so (see rocketgym._lib).
"""

from collections import namedtuple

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
    "Task",
    "tasks",
]

Task = namedtuple("Task", "name config id summary")
Task.__doc__ = "A rung of the task ladder: its name, config spec, Gymnasium id and a one-line summary."


def tasks(continuous=False):
    """The task ladder, easiest first, as Task(name, config, id, summary): the library's one table
    (rg_ladder_rung), which ``evaluate --list-tasks`` prints too. With ``continuous=True``, the
    continuous form of each rung that has one (the same rocket and task with a box action space),
    from the same table: Task("NAME-continuous", "builtin:NAME-continuous", its id, e.g.
    RocketTakeoffContinuous-v0, the rung's summary). Each id of both lists is registered with
    Gymnasium, making RocketTakeoffEnv(config=config)."""
    rows = _core.ladder()
    if not continuous:
        return [Task(name, config, id_, summary) for name, config, id_, summary, _, _ in rows]
    return [Task(form.removeprefix("builtin:"), form, form_id, summary)
            for _, _, _, summary, form, form_id in rows if form is not None]


def _register():
    for task in tasks() + tasks(continuous=True):
        if task.id in gymnasium.registry:
            continue
        gymnasium.register(
            id=task.id,
            entry_point="rocketgym.env:RocketTakeoffEnv",
            vector_entry_point="rocketgym.vector:VectorEnv",
            # No step limit: each config's episodes truncate themselves at their own horizon (110 steps
            # at most for builtin:takeoff, 150 for builtin:paper); a limit here would hold for one only,
            # and would cut a make(id, config=...) of another config short.
            max_episode_steps=None,
            kwargs={"config": task.config},
        )


_register()
