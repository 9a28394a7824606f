"""The Gymnasium path: with real Gymnasium when installed (env checker, make, make_vec), and
always with a tiny stand-in package (tests/fake_gymnasium) so the subclassing and registration
code runs here too."""

import os
import subprocess
import sys

import numpy as np
import pytest

import rocketgym
from helpers import subprocess_env

HERE = os.path.dirname(os.path.abspath(__file__))

try:
    import gymnasium

    REAL = rocketgym.HAVE_GYMNASIUM
except ImportError:
    REAL = False

FAKE_CHECK = r"""
import numpy as np, gymnasium, rocketgym
assert rocketgym.HAVE_GYMNASIUM
assert gymnasium.__version__.endswith("-fake")
spec = gymnasium.registry["RocketTakeoff-v0"]
assert spec.entry_point == "rocketgym.env:RocketTakeoffEnv"
assert spec.vector_entry_point == "rocketgym.vector:VectorEnv"
e = rocketgym.RocketTakeoffEnv()
assert isinstance(e, gymnasium.Env)
obs, info = e.reset(seed=3)
assert e.np_random_seed == 3
obs, r, te, tr, info = e.step(e.action_space.sample())
v = rocketgym.VectorEnv(3)
assert isinstance(v, gymnasium.vector.VectorEnv)
assert v.metadata["autoreset_mode"] is gymnasium.vector.AutoresetMode.NEXT_STEP
v.reset(seed=1)
v.step(v.action_space.sample())
v.close()
e.close()
print("fake gymnasium ok")
"""


def test_with_fake_gymnasium():
    env = subprocess_env()
    env["PYTHONPATH"] = os.path.join(HERE, "fake_gymnasium") + os.pathsep + env["PYTHONPATH"]
    env.pop("ROCKETGYM_NO_GYMNASIUM", None)
    r = subprocess.run([sys.executable, "-c", FAKE_CHECK], env=env, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert "fake gymnasium ok" in r.stdout


def test_without_gymnasium_forced():
    r = subprocess.run([sys.executable, "-c", "import rocketgym; print(rocketgym.HAVE_GYMNASIUM)"],
                       env=subprocess_env(ROCKETGYM_NO_GYMNASIUM="1"), capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and r.stdout.strip() == "False", r.stderr


@pytest.mark.skipif(not REAL, reason="Gymnasium >= 1.0 is not installed")
def test_real_gymnasium_env_checker():
    from gymnasium.utils.env_checker import check_env

    env = rocketgym.RocketTakeoffEnv()
    assert isinstance(env, gymnasium.Env)
    check_env(env, skip_render_check=True)
    env.close()


@pytest.mark.skipif(not REAL, reason="Gymnasium >= 1.0 is not installed")
def test_real_gymnasium_make():
    env = gymnasium.make("RocketTakeoff-v0")
    obs, info = env.reset(seed=0)
    assert env.observation_space.contains(obs)
    env.step(env.action_space.sample())
    env.close()
    if hasattr(gymnasium, "make_vec"):
        venv = gymnasium.make_vec("RocketTakeoff-v0", num_envs=4, vectorization_mode="vector_entry_point")
        obs, _ = venv.reset(seed=0)
        assert obs.shape == (4, 18)
        venv.step(np.zeros(4, dtype=np.int64))
        venv.close()
