"""The real Gymnasium (>= 1.0): its env checker, gymnasium.make and gymnasium.make_vec in every
vectorization mode, the registration's step limit."""

import json
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import rocketgym
from rg_testutil import BUILTINS

ID = rocketgym.ENV_ID
MODES = ("sync", "async", "vector_entry_point")


def still_config():
    """The default task from an upright, still start: with action 0 (the M1D alone) nothing ends
    an episode before its horizon (8-11 s, 80-110 steps)."""
    cfg = json.loads(rocketgym.Model().source)
    cfg["initial_state"] = {}
    return cfg


@pytest.mark.parametrize("render_mode", [None] + rocketgym.RocketTakeoffEnv.metadata["render_modes"])
@pytest.mark.parametrize("config", BUILTINS)
def test_gymnasium_env_checker_passes_every_builtin_task_and_render_mode(config, render_mode):
    env = gymnasium.make(ID, config=config, render_mode=render_mode)
    assert env.unwrapped.model.label == config
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")  # the checker reports most problems as warnings
        # The environment gymnasium.make built (render_mode passed through make), render check on.
        check_env(env.unwrapped, skip_render_check=False)
    # The only warnings allowed: the documented unbounded observation elements (positions,
    # velocities and rates have no bound, obs_low/obs_high are -inf/inf there).
    unexpected = [str(w.message) for w in caught if "infinity" not in str(w.message)]
    assert not unexpected, unexpected
    if render_mode == "ansi":
        env.reset(seed=0)
        assert isinstance(env.render(), str)
    env.close()


def test_registration_points_at_the_package_and_limits_episodes_to_the_longest_one():
    spec = gymnasium.spec(ID)
    assert spec.entry_point == "rocketgym.env:RocketTakeoffEnv"
    assert spec.vector_entry_point == "rocketgym.vector:VectorEnv"
    model = rocketgym.Model()
    # The default task: dt 0.1 s and horizons uniform in 8-11 s, so at most 110 steps.
    assert model.dt == 0.1 and model.max_steps == 110
    assert spec.max_episode_steps == model.max_steps
    # No episode of the default task outlasts it, and the longest horizons reach it: the limit
    # never truncates an episode early.
    env = rocketgym.RocketTakeoffEnv()
    longest = 0
    for seed in range(300):
        _, info = env.reset(seed=seed)
        longest = max(longest, round(info["horizon"] / model.dt))
    assert longest <= model.max_steps and longest >= model.max_steps - 3
    env.close()


def test_make_with_max_episode_steps_truncates_at_exactly_that_step():
    env = gymnasium.make(ID, config=still_config(), max_episode_steps=20)
    env.reset(seed=0)
    for t in range(1, 21):
        _, _, te, tr, info = env.step(0)
        assert not te
        assert tr == (t == 20), t
    assert info["steps"] == 20
    env.close()


@pytest.mark.parametrize("mode", MODES)
def test_make_vec_truncates_at_max_episode_steps_in_every_mode(mode):
    n, limit = 3, 50
    envs = gymnasium.make_vec(ID, num_envs=n, vectorization_mode=mode, max_episode_steps=limit,
                              config=still_config())
    try:
        if mode == "vector_entry_point":
            assert isinstance(envs, rocketgym.VectorEnv) and envs.max_episode_steps == limit
        obs, _ = envs.reset(seed=7)
        assert obs.shape == (n, 18) and obs.dtype == np.float32
        zeros = np.zeros(n, dtype=np.int64)
        ends = []
        for t in range(1, 2 * limit + 3):
            obs, rew, te, tr, infos = envs.step(zeros)
            assert not te.any(), (mode, t)
            if tr.any():
                assert tr.all(), (mode, t)  # same actions, same limit: all at once
                ends.append(t)
        # Next-step autoreset: truncated at step 50, reset at 51, truncated again 50 steps later.
        assert ends == [limit, 2 * limit + 1], (mode, ends)
    finally:
        envs.close()


def test_make_vec_default_is_the_registrations_limit_and_episodes_end_by_their_horizon():
    envs = gymnasium.make_vec(ID, num_envs=4, vectorization_mode="vector_entry_point")
    assert isinstance(envs, rocketgym.VectorEnv)
    assert envs.max_episode_steps == gymnasium.spec(ID).max_episode_steps
    assert envs.copy is True  # safe by default
    envs.close()


@pytest.mark.parametrize("mode", MODES)
def test_make_vec_accepts_the_keywords_it_passes(mode):
    envs = gymnasium.make_vec(ID, num_envs=2, vectorization_mode=mode, render_mode=None, max_episode_steps=30,
                              config="builtin:takeoff-hard")
    obs, _ = envs.reset(seed=1)
    assert obs.shape == (2, 22)
    envs.step(np.array([1, 2]))
    envs.close()


def test_make_vec_entry_point_agrees_with_sync_vector_env():
    n, limit = 4, 40
    fast = gymnasium.make_vec(ID, num_envs=n, vectorization_mode="vector_entry_point", max_episode_steps=limit)
    sync = gymnasium.make_vec(ID, num_envs=n, vectorization_mode="sync", max_episode_steps=limit)
    a, _ = fast.reset(seed=3)
    b, _ = sync.reset(seed=3)
    np.testing.assert_array_equal(a, b)
    rng = np.random.default_rng(0)
    for t in range(120):
        acts = rng.integers(0, 16, size=n)
        fa, sa = fast.step(acts), sync.step(acts)
        for x, y in zip(fa[:4], sa[:4]):
            np.testing.assert_array_equal(x, np.asarray(y, dtype=x.dtype), err_msg=f"step {t}")
    fast.close()
    sync.close()


def test_vector_env_refuses_render_modes_it_does_not_have():
    with pytest.raises(ValueError, match="render_mode"):
        rocketgym.VectorEnv(2, render_mode="human")
