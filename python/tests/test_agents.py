"""Policies through the library's agents API: baselines, linear policy files (save_linear_policy,
load_policy), batch and single actions, evaluate against Python rollouts and across threads."""

import json
import os

import numpy as np
import pytest

import rocketgym


def rollout(policy, config, seed, episodes, pass_key=True):
    """Python rollouts of policy on evaluate's episodes: [(return, bound, max_altitude, failure)]."""
    env = rocketgym.RocketTakeoffEnv(config)
    out = []
    for j in range(episodes):
        key = rocketgym.eval_seed(seed, j)
        obs, info = env.reset(seed=key)
        t = 0
        while True:
            a = policy(obs, step=t, episode_key=key) if pass_key else policy(obs)
            obs, _, te, tr, info = env.step(a)
            t += 1
            if te or tr:
                break
        out.append((info["episode_return"], info["bound"], info["max_altitude"], info["failure"]))
    env.close()
    return out


def check_agree(result, rows):
    rets = np.array([r[0] for r in rows])
    bounds = np.array([r[1] for r in rows])
    assert result["episodes"] == len(rows)
    np.testing.assert_array_equal(result["returns"], rets)
    assert result["mean_return"] == pytest.approx(rets.mean(), rel=1e-12, abs=1e-9)
    assert result["std_return"] == pytest.approx(rets.std(), rel=1e-9, abs=1e-9)
    assert result["mean_bound"] == pytest.approx(bounds.mean(), rel=1e-12)
    assert result["bound_fraction"] == pytest.approx(rets.sum() / bounds.sum(), rel=1e-12, abs=1e-12)
    assert result["mean_max_altitude"] == pytest.approx(np.mean([r[2] for r in rows]), rel=1e-12, abs=1e-9)
    assert result["success_rate"] == pytest.approx(np.mean([r[3] == 0 for r in rows]))


def test_eval_seed():
    s = rocketgym.eval_seed(0, 0)
    assert s >> 63 == 1 and s != rocketgym.eval_seed(0, 1) and s != rocketgym.eval_seed(1, 0)


@pytest.mark.parametrize("name", ["pd", "random", "idle"])
def test_baseline_evaluate_equals_python_rollouts(name):
    p = rocketgym.baseline_policy(name)
    assert p.kind == name and p.obs_size == 18 and p.action_count == 16
    result = rocketgym.evaluate(p, episodes=12, seed=5, returns=True)
    assert set(result) == set(rocketgym.agents.EVAL_KEYS) | {"returns"}
    check_agree(result, rollout(p, None, 5, 12))
    again = rocketgym.evaluate(p, episodes=12, seed=5, threads=2)
    assert {k: again[k] for k in again} == {k: result[k] for k in again}


def test_save_linear_policy_then_load_policy_round_trips_the_linear_rule_and_agrees_with_evaluate(tmp_path):
    model = rocketgym.Model()
    rng = np.random.default_rng(7)
    w = rng.standard_normal((model.action_bits, model.obs_size))
    mean = rng.normal(0, 0.1, model.obs_size)
    std = rng.uniform(0.5, 2.0, model.obs_size)
    path = str(tmp_path / "linear.json")
    rocketgym.save_linear_policy(path, w, mean, std)
    with open(path) as f:
        doc = json.load(f)
    assert doc["format"] == "rocketgym-policy" and doc["kind"] == "linear"
    policy = rocketgym.load_policy(path)
    assert policy.kind == "linear"
    result = rocketgym.evaluate(path, episodes=16, seed=2, returns=True)
    assert set(result) - {"returns"} == set(rocketgym.agents.EVAL_KEYS)
    for k in rocketgym.agents.EVAL_KEYS:
        assert isinstance(result[k], int if k == "episodes" else float)
    check_agree(result, rollout(policy, None, 2, 16, pass_key=False))
    # The policy computes the documented linear rule.
    env = rocketgym.RocketTakeoffEnv()
    obs, _ = env.reset(seed=1)
    batch = [obs]
    for a in range(40):
        obs, *_ = env.step(a % 16)
        batch.append(obs)
    batch = np.array(batch)
    scores = ((batch.astype(np.float64) - mean) / std) @ w.T
    expect = (scores > 0) @ (1 << np.arange(model.action_bits))
    got = policy(batch)
    assert got.dtype == np.int32 and got.shape == (len(batch),)
    clear = np.all(np.abs(scores) > 1e-9, axis=1)
    np.testing.assert_array_equal(got[clear], expect[clear])
    assert [policy(o) for o in batch] == got.tolist()
    # Saving the loaded policy writes the same file.
    again = str(tmp_path / "again.json")
    policy.save(again)
    with open(path, "rb") as f, open(again, "rb") as g:
        assert f.read() == g.read()
    env.close()


def test_load_policy_with_a_config_evaluates_in_that_config(tmp_path, takeoff_json):
    model = rocketgym.Model()
    path = str(tmp_path / "zero.json")
    rocketgym.save_linear_policy(path, np.zeros((model.action_bits, model.obs_size)))
    p = rocketgym.load_policy(path, config=takeoff_json)
    r1 = rocketgym.evaluate(p, episodes=4, seed=0)
    r2 = rocketgym.evaluate(path, episodes=4, seed=0, config="builtin:takeoff")
    assert r1 == r2
    hard = rocketgym.Model("builtin:takeoff-hard")
    if hard.obs_size != model.obs_size or hard.action_count != model.action_count:
        with pytest.raises(rocketgym.ConfigError):
            rocketgym.load_policy(path, config=hard)


def test_load_policy_errors(tmp_path):
    with pytest.raises(rocketgym.ConfigError, match="missing.json"):
        rocketgym.load_policy(str(tmp_path / "missing.json"))
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"format": "something-else"}))
    with pytest.raises(rocketgym.ConfigError, match="not a rocketgym policy"):
        rocketgym.load_policy(str(bad))
    good = str(tmp_path / "good.json")
    rocketgym.save_linear_policy(good, np.ones((4, 18)))
    with open(good, "rb") as f:
        text = f.read()
    cut = tmp_path / "cut.json"
    cut.write_bytes(text[: len(text) // 2])
    with pytest.raises(rocketgym.ConfigError, match="cut.json"):
        rocketgym.load_policy(cut)
    with pytest.raises(ValueError, match=r"weights must have shape \(4, 18\)"):
        rocketgym.save_linear_policy(str(tmp_path / "x.json"), np.zeros((2, 3)))
    with pytest.raises(rocketgym.ConfigError):
        rocketgym.baseline_policy("no-such-baseline")
    with pytest.raises(TypeError):
        rocketgym.baseline_policy(3)


def test_policy_batch_and_single_actions_agree(tmp_path):
    rng = np.random.default_rng(11)
    v = rocketgym.VectorEnv(64)
    obs, _ = v.reset(seed=1)
    for _ in range(10):
        obs, *_ = v.step(rng.integers(0, 16, size=64))
    w = rng.standard_normal((4, 18))
    path = rocketgym.save_linear_policy(str(tmp_path / "p.json"), w, obs.mean(axis=0), obs.std(axis=0) + 1e-3)
    p = rocketgym.load_policy(path)
    batch = p(obs)
    assert batch.dtype == np.int32 and batch.shape == (64,)
    assert [p(o) for o in obs] == batch.tolist()
    assert len(set(batch.tolist())) > 1  # not a constant policy: the comparison can fail
    assert p(obs[:0]).shape == (0,)
    v.close()


@pytest.mark.parametrize("name", ["pd", "random"])
def test_evaluate_is_the_same_on_any_number_of_threads(name):
    p = rocketgym.baseline_policy(name)
    one = rocketgym.evaluate(p, episodes=40, seed=9, threads=1, returns=True)
    for threads in (2, 3):
        many = rocketgym.evaluate(p, episodes=40, seed=9, threads=threads, returns=True)
        np.testing.assert_array_equal(many.pop("returns"), one["returns"])
        assert many == {k: v for k, v in one.items() if k != "returns"}
    assert np.ptp(one["returns"]) > 0  # the episodes differ: the comparison can fail


def test_save_linear_policy_on_an_unwritable_path_raises_and_leaves_no_temporary_file(tmp_path):
    w = np.zeros((4, 18))
    target = tmp_path / "a-directory"
    target.mkdir()  # the rename over a directory fails after the temporary file was written
    with pytest.raises((OSError, rocketgym.RocketGymError)) as e:
        rocketgym.save_linear_policy(str(target), w)
    assert str(target) in str(e.value)
    assert "[Errno" not in str(e.value)  # the library's message, not a garbled OSError
    assert sorted(os.listdir(tmp_path)) == ["a-directory"] and os.listdir(target) == []
    missing = tmp_path / "no" / "such" / "dir" / "p.json"
    with pytest.raises((OSError, rocketgym.RocketGymError), match="no/such/dir"):
        rocketgym.save_linear_policy(missing, w)
    assert sorted(os.listdir(tmp_path)) == ["a-directory"]
    # str, bytes and os.PathLike paths all write the file.
    for p in (str(tmp_path / "s.json"), os.fsencode(str(tmp_path / "b.json")), tmp_path / "p.json"):
        rocketgym.save_linear_policy(p, w)
    assert sorted(os.listdir(tmp_path)) == ["a-directory", "b.json", "p.json", "s.json"]
