"""VectorEnv: Gymnasium VectorEnv semantics, next-step autoreset, agreement with single envs."""

import numpy as np
import pytest

import rocketgym


def _mode_value(m):
    return getattr(m, "value", m)


def test_spaces_and_metadata():
    v = rocketgym.VectorEnv(6)
    e = rocketgym.RocketTakeoffEnv()
    assert v.num_envs == 6 and v.num_threads == 1
    assert _mode_value(v.metadata["autoreset_mode"]) == "NextStep"
    assert v.single_observation_space == e.observation_space
    assert v.single_action_space == e.action_space
    assert v.observation_space.shape == (6, 18) and v.observation_space.dtype == np.float32
    assert np.array_equal(v.observation_space.low[3], e.observation_space.low)
    assert v.action_space.shape == (6,)
    assert np.array_equal(v.action_space.nvec, np.full(6, 16))
    a = v.action_space.sample()
    assert a.shape == (6,) and v.action_space.contains(a)
    obs, infos = v.reset(seed=0)
    assert obs.shape == (6, 18) and obs.dtype == np.float32 and infos == {}
    assert v.observation_space.contains(obs)
    obs, rew, te, tr, infos = v.step(a)
    assert obs.shape == (6, 18) and obs.dtype == np.float32
    assert rew.shape == (6,) and rew.dtype == np.float32
    assert te.dtype == np.bool_ and tr.dtype == np.bool_ and te.shape == tr.shape == (6,)
    assert isinstance(infos, dict)
    v.close()
    v.close()
    e.close()


def _singles_step(singles, ended, actions):
    """Steps single environments as next-step autoreset would."""
    rows = []
    for i, e in enumerate(singles):
        if ended[i]:
            o, _ = e.reset()
            rows.append((o, 0.0, False, False))
            ended[i] = False
        else:
            o, r, te, tr, _ = e.step(int(actions[i]))
            rows.append((o, r, te, tr))
            ended[i] = te or tr
    return rows


@pytest.mark.parametrize("threads, config", [(1, None), (2, None), (2, "builtin:takeoff-hard")])
def test_matches_single_envs_across_autoreset(threads, config):
    n, seed, steps = 9, 1000, 260
    v = rocketgym.VectorEnv(n, config, num_threads=threads)
    singles = [rocketgym.RocketTakeoffEnv(config) for _ in range(n)]
    obs, _ = v.reset(seed=seed)
    for i, e in enumerate(singles):
        o, _ = e.reset(seed=seed + i)
        assert np.array_equal(obs[i], o)
    rng = np.random.default_rng(3)
    ended = [False] * n
    autoresets = 0
    for t in range(steps):
        actions = rng.integers(0, 16, size=n)
        pending = list(ended)
        obs, rew, te, tr, _ = v.step(actions)
        rows = _singles_step(singles, ended, actions)
        for i, (o, r, a, b) in enumerate(rows):
            assert np.array_equal(obs[i], o), (t, i)
            assert rew[i] == np.float32(r), (t, i)
            assert bool(te[i]) == a and bool(tr[i]) == b, (t, i)
            if pending[i]:
                autoresets += 1
                assert rew[i] == 0 and not te[i] and not tr[i] and obs[i, 12] == 1.0
    assert autoresets >= n  # every environment went through at least one autoreset
    v.close()
    for e in singles:
        e.close()


def test_buffers_persistent_or_copied():
    v = rocketgym.VectorEnv(4)
    o1, _ = v.reset(seed=1)
    r1 = v.step(np.zeros(4, dtype=np.int32))
    r2 = v.step(np.zeros(4, dtype=np.int32))
    for a, b in zip(r1[:4], r2[:4]):
        assert a is b  # the persistent buffers, rewritten in place
    assert r1[0] is o1
    v.close()
    c = rocketgym.VectorEnv(4, copy=True)
    o1, _ = c.reset(seed=1)
    s1 = c.step([0, 0, 0, 0])
    s2 = c.step([0, 0, 0, 0])
    for a, b in zip(s1[:4], s2[:4]):
        assert a is not b and not np.shares_memory(a, b)
    assert not np.array_equal(s1[0], s2[0])
    c.close()


def test_reset_seed_forms():
    n = 5
    v = rocketgym.VectorEnv(n)
    a, _ = v.reset(seed=50)
    a = a.copy()
    b, _ = v.reset(seed=[50 + i for i in range(n)])
    assert np.array_equal(a, b)
    c, _ = v.reset(seed=[7, 7, 7, 7, 7])
    assert all(np.array_equal(c[0], c[i]) for i in range(n))
    with pytest.raises(ValueError):
        v.reset(seed=[1, 2])
    with pytest.raises(ValueError):
        v.reset(seed=-3)
    with pytest.raises(ValueError):
        v.reset(seed=0, options={"reset_mask": np.ones(n, bool)})
    v.close()


def test_reset_without_seed_is_reproducible_after_seeded_reset():
    outs = []
    for _ in range(2):
        v = rocketgym.VectorEnv(3)
        v.reset(seed=9)
        outs.append(v.reset()[0].copy())
        outs.append(v.reset()[0].copy())
        v.close()
    assert np.array_equal(outs[0], outs[2]) and np.array_equal(outs[1], outs[3])
    assert not np.array_equal(outs[0], outs[1])


def test_actions_accepted_forms():
    v = rocketgym.VectorEnv(3)
    v.reset(seed=0)
    for a in ([1, 2, 3], np.array([1, 2, 3], dtype=np.int64), np.array([1, 2, 3], dtype=np.uint8),
              np.array([1, 2, 3], dtype=np.int32), (1, 2, 3)):
        v.step(a)
    one = rocketgym.VectorEnv(1)
    one.reset(seed=0)
    one.step(3)
    one.step(np.int64(2))
    v.close()
    one.close()


def test_step_before_reset_and_after_close():
    v = rocketgym.VectorEnv(2)
    with pytest.raises(rocketgym.StateError, match="before reset"):
        v.step([0, 0])
    v.close()
    with pytest.raises(rocketgym.StateError):
        v.step([0, 0])
    with pytest.raises(rocketgym.StateError):
        v.reset(seed=0)


def test_states():
    v = rocketgym.VectorEnv(3)
    obs, _ = v.reset(seed=4)
    s = v.states()
    assert s.shape == (3, 12) and s.dtype == np.float64
    assert np.array_equal(s.astype(np.float32), obs[:, :12])
    v.close()
