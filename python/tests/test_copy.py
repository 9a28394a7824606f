"""copy.copy, copy.deepcopy and pickle of RocketTakeoffEnv and VectorEnv: faithful, independent
environments (the same config, state and random streams: the next steps agree bit for bit),
never sharing the C environment (closing one leaves the other working)."""

import copy
import json
import pickle
import subprocess
import sys

import gymnasium
import numpy as np
import pytest

import rocketgym

COPIERS = {
    "copy": copy.copy,
    "deepcopy": copy.deepcopy,
    "pickle": lambda x: pickle.loads(pickle.dumps(x)),
}


def _single_run(env, actions):
    """Steps through actions (reset() at episode ends); every output, for exact comparison."""
    out = []
    for a in actions:
        obs, r, te, tr, info = env.step(int(a))
        out.append((obs.tobytes(), r, te, tr, info))
        if te or tr:
            obs, info = env.reset()
            out.append((obs.tobytes(), info))
    return out


def _vector_run(envs, actions):
    out = []
    for a in actions:
        obs, r, te, tr, infos = envs.step(a)
        out.append((obs.tobytes(), r.tobytes(), te.tobytes(), tr.tobytes(),
                    {k: v.tobytes() for k, v in infos.items()}))
    return out


@pytest.mark.parametrize("how", COPIERS)
def test_a_single_env_copy_mid_episode_steps_like_the_original_and_outlives_its_close(how):
    env = rocketgym.RocketTakeoffEnv("builtin:takeoff-hard", render_mode="ansi")
    env.reset(seed=12)
    for a in (3, 5, 0, 9):
        env.step(a)
    dup = COPIERS[how](env)
    assert dup is not env and dup._env is not env._env
    assert dup.render_mode == "ansi" and dup.model.label == "builtin:takeoff-hard"
    assert dup.render() == env.render()
    np.testing.assert_array_equal(dup.state(), env.state())
    actions = np.random.default_rng(1).integers(0, 16, size=100)
    a = _single_run(env, actions[:50])
    b = _single_run(dup, actions[:50])
    assert a == b  # across episode ends: the random streams were copied too
    dup.close()
    with pytest.raises(rocketgym.StateError):
        dup.step(0)
    # The original steps on after its copy was closed (the old bug: a double free).
    env.step(0)
    env.reset(seed=3)
    env.step(1)
    env.close()


def _heavier():
    """A config given as a dict (its copies carry the config text, not a path)."""
    cfg = json.loads(rocketgym.Model().source)
    cfg["rocket"]["height"] *= 1.25
    return cfg


@pytest.mark.parametrize("config", [None, "dict"])
@pytest.mark.parametrize("how", COPIERS)
def test_a_single_env_copy_runs_the_same_100_steps(how, config):
    env = rocketgym.RocketTakeoffEnv(_heavier() if config == "dict" else config)
    env.reset(seed=40)
    env.step(2)
    dup = COPIERS[how](env)
    assert dup.model.source == env.model.source and dup.model.label == env.model.label
    actions = np.random.default_rng(2).integers(0, 16, size=100)
    assert _single_run(env, actions) == _single_run(dup, actions)
    # Stepping the copy does not move the original.
    before = env.state()
    dup.step(0)
    np.testing.assert_array_equal(env.state(), before)
    env.close()
    dup.step(0)  # and closing the original leaves the copy working
    dup.close()


@pytest.mark.parametrize("how", COPIERS)
def test_a_single_env_copy_has_an_equal_but_independent_np_random(how):
    env = rocketgym.RocketTakeoffEnv()
    env.reset(seed=77)
    env.np_random.random()
    dup = COPIERS[how](env)
    assert dup.np_random is not env.np_random and dup.np_random_seed == env.np_random_seed == 77
    x = dup.np_random.random(4)
    y = env.np_random.random(4)
    np.testing.assert_array_equal(x, y)  # the same stream, drawn independently
    ref = copy.deepcopy(env.np_random)
    dup.np_random.random(10)  # draws from the copy do not advance the original's stream
    assert env.np_random.random() == ref.random()
    env.close()
    dup.close()


@pytest.mark.parametrize("how", COPIERS)
def test_an_env_never_reset_copies_and_its_copy_needs_a_reset_too(how):
    env = rocketgym.RocketTakeoffEnv()
    dup = COPIERS[how](env)
    with pytest.raises(rocketgym.StateError, match="before reset"):
        dup.step(0)
    a, _ = env.reset(seed=5)
    b, _ = dup.reset(seed=5)
    np.testing.assert_array_equal(a, b)
    env.close()
    dup.close()


@pytest.mark.parametrize("how", COPIERS)
def test_an_ended_episode_copies_as_ended(how):
    env = rocketgym.RocketTakeoffEnv()
    env.reset(seed=4)
    while True:
        _, _, te, tr, _ = env.step(1)  # T1 alone tips the rocket over
        if te or tr:
            break
    dup = COPIERS[how](env)
    with pytest.raises(rocketgym.StateError, match="episode ended"):
        dup.step(0)
    assert dup.reset()[1] == env.reset()[1]


def test_a_closed_env_refuses_to_copy():
    env = rocketgym.RocketTakeoffEnv()
    env.reset(seed=0)
    env.close()
    for how in COPIERS.values():
        with pytest.raises(rocketgym.StateError, match="closed"):
            how(env)


def test_gymnasium_make_wrapped_env_deepcopies():
    env = gymnasium.make(rocketgym.ENV_ID, max_episode_steps=30)
    env.reset(seed=8)
    env.step(1)
    dup = copy.deepcopy(env)
    assert dup.unwrapped is not env.unwrapped
    for t in range(40):
        x, y = env.step(t % 4), dup.step(t % 4)
        np.testing.assert_array_equal(x[0], y[0])
        assert x[1:] == y[1:]
        if x[2] or x[3]:
            break
    dup.close()
    env.step(0) if not (x[2] or x[3]) else env.reset()
    env.close()


def test_a_pickled_env_steps_the_same_in_another_process():
    env = rocketgym.RocketTakeoffEnv()
    env.reset(seed=21)
    env.step(6)
    blob = pickle.dumps(env)
    actions = list(range(16)) * 2
    expect = [(o.tolist(), r, te, tr) for o, r, te, tr, _ in (env.step(a) for a in actions)]
    code = ("import pickle, sys\n"
            "env = pickle.loads(sys.stdin.buffer.read())\n"
            f"out = [env.step(a)[:4] for a in {actions!r}]\n"
            "print(repr([(o.tolist(), r, te, tr) for o, r, te, tr in out]))\n")
    r = subprocess.run([sys.executable, "-c", code], input=blob, capture_output=True, timeout=60)
    assert r.returncode == 0, r.stderr.decode()
    assert eval(r.stdout.decode()) == expect  # repr of floats round-trips exactly
    env.close()


def test_a_damaged_snapshot_is_refused_with_an_error():
    env = rocketgym.RocketTakeoffEnv()
    env.reset(seed=0)
    _, args = env.__reduce__()
    model, mode, snapshot, rng, rng_seed = args
    rebuild = env.__reduce__()[0]
    with pytest.raises(rocketgym.RocketGymError):
        rebuild(model, mode, b"not a snapshot", rng, rng_seed)
    with pytest.raises(rocketgym.RocketGymError):
        rebuild(rocketgym.Model("builtin:paper"), mode, snapshot, rng, rng_seed)  # another config
    env.close()


# -- VectorEnv -------------------------------------------------------------------------------------


@pytest.mark.parametrize("how", COPIERS)
def test_a_vector_env_copy_mid_episode_runs_the_same_100_steps_across_autoresets(how):
    n = 5
    v = rocketgym.VectorEnv(n, num_threads=2, max_episode_steps=60)
    v.reset(seed=3)
    rng = np.random.default_rng(4)
    for _ in range(17):
        v.step(rng.integers(0, 16, size=n))
    dup = COPIERS[how](v)
    assert dup._vec is not v._vec
    assert (dup.num_envs, dup.num_threads, dup.copy, dup.max_episode_steps) == (n, 2, True, 60)
    np.testing.assert_array_equal(dup.states(), v.states())
    actions = rng.integers(0, 16, size=(100, n))
    a = _vector_run(v, actions)
    b = _vector_run(dup, actions)
    assert sum(1 for row in a if row[4]) >= 2  # episode ends (with infos) happened
    assert a == b
    dup.close()
    with pytest.raises(rocketgym.StateError):
        dup.step(np.zeros(n, dtype=np.int32))
    v.step(np.zeros(n, dtype=np.int32))  # the original steps on after its copy was closed
    v.reset()
    v.close()


@pytest.mark.parametrize("how", COPIERS)
def test_a_vector_env_copy_keeps_its_settings_and_its_own_buffers(how):
    v = rocketgym.VectorEnv(3, "builtin:takeoff-hard", copy=False)
    obs, _ = v.reset(seed=1)
    dup = COPIERS[how](v)
    assert dup.copy is False and dup.model.label == "builtin:takeoff-hard"
    dobs, *_ = dup.step(np.zeros(3, dtype=np.int32))
    assert not np.shares_memory(dobs, obs)
    assert np.all(obs[:, 12] == 1.0)  # the original's buffer is untouched by the copy's step
    dup.close()
    v.close()


@pytest.mark.parametrize("how", COPIERS)
def test_a_vector_env_copy_has_an_equal_but_independent_np_random_and_streams(how):
    v = rocketgym.VectorEnv(2)
    v.reset(seed=6)
    dup = COPIERS[how](v)
    assert dup.np_random is not v.np_random
    a, _ = v.reset()  # unseeded resets continue each environment's stream: the same in both
    b, _ = dup.reset()
    np.testing.assert_array_equal(a, b)
    x = dup.np_random.random(5)
    np.testing.assert_array_equal(v.np_random.random(5), x)  # equal generators, each its own state
    dup.np_random.random(5)
    assert v.np_random.random() != dup.np_random.random()
    c, _ = dup.reset()
    d, _ = v.reset()
    np.testing.assert_array_equal(c, d)  # np_random's draws do not touch the streams
    v.close()
    dup.close()


@pytest.mark.parametrize("how", COPIERS)
def test_a_vector_env_never_or_partly_reset_copies_faithfully(how):
    v = rocketgym.VectorEnv(3)
    dup = COPIERS[how](v)
    with pytest.raises(rocketgym.StateError, match="before reset"):
        dup.step(np.zeros(3, dtype=np.int32))
    v.close()
    dup.close()
    # One environment reset, the others not: the copy keeps the one's episode.
    v = rocketgym.VectorEnv(3)
    first = np.array([True, False, False])
    v.reset(seed=[1, None, None], options={"reset_mask": first})
    dup = COPIERS[how](v)
    for x in (v, dup):
        x.reset(seed=[None, 5, 6], options={"reset_mask": ~first})
    np.testing.assert_array_equal(dup.states(), v.states())
    actions = np.random.default_rng(0).integers(0, 16, size=(30, 3))
    assert _vector_run(v, actions) == _vector_run(dup, actions)
    v.close()
    dup.close()
