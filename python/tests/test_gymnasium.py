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


def test_registration_points_at_the_package_and_leaves_the_step_limit_to_each_configs_horizon():
    spec = gymnasium.spec(ID)
    assert spec.entry_point == "rocketgym.env:RocketTakeoffEnv"
    assert spec.vector_entry_point == "rocketgym.vector:VectorEnv"
    assert spec.max_episode_steps is None  # one number could not hold for every config


def _longest_steps(model, seeds=300):
    env = rocketgym.RocketTakeoffEnv(model)
    longest = max(round(env.reset(seed=s)[1]["horizon"] / model.dt) for s in range(seeds))
    env.close()
    return longest


@pytest.mark.parametrize("config", BUILTINS)
def test_make_truncates_each_builtin_at_its_own_horizon_not_at_another_configs_limit(config):
    model = rocketgym.Model(config)
    env = gymnasium.make(ID, config=config)
    assert env.spec.max_episode_steps is None
    obs, info = env.reset(seed=0)
    horizon = round(info["horizon"] / model.dt)
    assert horizon <= model.max_steps and _longest_steps(model) >= model.max_steps - 3
    # With the main engine alone and a still start nothing but the horizon ends the episode.
    cfg = json.loads(model.source)
    cfg["initial_state"] = {}
    still = gymnasium.make(ID, config=cfg)
    _, info = still.reset(seed=0)
    horizon = round(info["horizon"] / model.dt)
    for t in range(1, horizon + 1):
        _, _, te, tr, info = still.step(0)
        if te or tr:
            break
    assert (t, te, tr, info["steps"]) == (horizon, False, True, horizon), config
    env.close()
    still.close()


def test_make_and_make_vec_run_builtin_paper_to_its_15_s_horizon():
    # builtin:paper's horizon is 15 s (150 steps): longer than builtin:takeoff's longest (110).
    assert rocketgym.Model("builtin:paper").max_steps == 150 > rocketgym.Model().max_steps
    env = gymnasium.make(ID, config="builtin:paper")
    env.reset(seed=0)
    steps = 0
    while True:
        _, _, te, tr, info = env.step(0)
        steps += 1
        if te or tr:
            break
    assert (steps, te, tr) == (150, False, True)
    env.close()
    for mode in MODES:
        envs = gymnasium.make_vec(ID, num_envs=2, vectorization_mode=mode, config="builtin:paper")
        envs.reset(seed=0)
        ends = [t for t in range(1, 152) if envs.step(np.zeros(2, dtype=np.int64))[3].any()]
        assert ends == [150], (mode, ends)
        envs.close()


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


def test_make_vec_default_has_no_step_limit_and_episodes_end_by_their_horizon():
    envs = gymnasium.make_vec(ID, num_envs=4, vectorization_mode="vector_entry_point")
    assert isinstance(envs, rocketgym.VectorEnv)
    assert envs.max_episode_steps is None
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
