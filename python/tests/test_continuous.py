"""The continuous form of the tasks (builtin:takeoff-continuous, RocketTakeoffContinuous-v0): a
float32 Box of duty cycles in Gymnasium's terms, its registration derived from the ladder, the
actions' conversion and errors in one and in N environments, clipping against refusal, seeding,
copies, plumes drawn by duty and policies acting in the box."""

import copy
import pickle
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import rocketgym
from rocketgym import InvalidActionError

ID = "RocketTakeoffContinuous-v0"
CONFIG = "builtin:takeoff-continuous"
DUTIES = 4  # T1..T4 of the default task
SPACE = r"Box\(0\.0, 1\.0, \(4,\), float32\)"


def random_duties(rng, shape):
    return rng.random(shape, dtype=np.float32)


def test_the_continuous_id_makes_a_float32_box_of_each_thrusters_duty():
    env = gymnasium.make(ID)
    u = env.unwrapped
    assert isinstance(u, rocketgym.RocketTakeoffEnv) and u.model.label == CONFIG
    assert env.action_space == gymnasium.spaces.Box(0.0, 1.0, (DUTIES,), np.float32)
    assert env.action_space.dtype == np.float32
    s = u.model.action_space
    assert s["kind"] == "box" and s["dims"] == DUTIES and s["names"] == u.action_engines == ("T1", "T2", "T3", "T4")
    np.testing.assert_array_equal(env.action_space.low, np.float32(s["low"]))
    np.testing.assert_array_equal(env.action_space.high, np.float32(s["high"]))
    assert env.observation_space == gymnasium.make(rocketgym.ENV_ID).observation_space
    assert env.spec.max_episode_steps is None
    assert gymnasium.spec(ID).vector_entry_point == "rocketgym.vector:VectorEnv"
    env.close()


def test_continuous_tasks_are_named_after_their_rungs_and_registered():
    forms = rocketgym.tasks(continuous=True)
    rungs = {t.config: t for t in rocketgym.tasks()}
    assert forms and forms[0].id == ID and forms[0].config == CONFIG
    for t in forms:
        rung = rungs[t.config.removesuffix("-continuous")]
        assert t.name == rung.name + "-continuous" and t.summary == rung.summary
        assert t.id == rung.id.replace("-v", "Continuous-v")
        assert t.config.removeprefix("builtin:") in rocketgym._core.BUILTINS
        assert gymnasium.spec(t.id).kwargs == {"config": t.config}
    # A rung without a continuous builtin has no continuous id.
    have = {t.config.removesuffix("-continuous") for t in forms}
    for config, rung in rungs.items():
        if config not in have:
            assert rung.id.replace("-v", "Continuous-v") not in gymnasium.registry


@pytest.mark.parametrize("render_mode", [None] + rocketgym.RocketTakeoffEnv.metadata["render_modes"])
@pytest.mark.parametrize("task", rocketgym.tasks(continuous=True), ids=lambda t: t.id)
def test_gymnasium_env_checker_passes_every_continuous_task_and_render_mode(task, render_mode):
    env = gymnasium.make(task.id, render_mode=render_mode)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped, skip_render_check=False)
    # As for the discrete tasks: only the unbounded observation elements are warned about, and,
    # where a throttle's dimension spans [floor, 1] (the command itself), SB3's advice of a
    # normalized Box that Gymnasium's check_env passes on.
    throttled = env.unwrapped.action_space.low[-1] > 0
    unexpected = [str(w.message) for w in caught if "infinity" not in str(w.message)
                  and not (throttled and "symmetric and normalized space" in str(w.message))]
    assert not unexpected, unexpected
    env.close()


def test_a_gimballed_box_takes_pitch_and_yaw_in_minus_1_1_and_passes_the_env_checker():
    # builtin:takeoff-gimbal: the four duties, the throttle in [0.57, 1], then the gimbal's two.
    env = gymnasium.make(ID, config="builtin:takeoff-gimbal", render_mode="rgb_array")
    u = env.unwrapped
    low = np.float32([0, 0, 0, 0, 0.57, -1, -1])
    assert env.action_space == gymnasium.spaces.Box(low, np.ones(7, np.float32), (7,), np.float32)
    assert u.action_engines == ("T1", "T2", "T3", "T4", "M1D", "gimbal_pitch", "gimbal_yaw")
    assert u.model.action_space["engines"][-3:] == (0, 0, 0)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(u, skip_render_check=False)
    # Only the unbounded observations and SB3's advice of a normalized Box (the throttle's [0.57, 1]).
    unexpected = [str(w.message) for w in caught if "infinity" not in str(w.message)
                  and "symmetric and normalized space" not in str(w.message)]
    assert not unexpected, unexpected
    # A command beyond [-1, 1] flies as its clipped value; NaN is refused.
    a, b = copy.deepcopy(u), copy.deepcopy(u)
    a.reset(seed=3)
    b.reset(seed=3)
    wild, tame = np.float32([0, 0, 0, 0, 1, 5, -9]), np.float32([0, 0, 0, 0, 1, 1, -1])
    for _ in range(5):
        oa, ra, *_ = a.step(wild)
        ob, rb, *_ = b.step(tame)
        np.testing.assert_array_equal(oa, ob)
        assert ra == rb
    with pytest.raises(InvalidActionError):
        a.step(np.float32([0, 0, 0, 0, 1, np.nan, 0]))
    env.close()


def test_every_way_of_writing_an_action_gives_the_float32_step():
    steps = []
    for action in ([1, 0, 0.5, 0.25], (1, 0, 0.5, 0.25), np.array([1, 0, 0.5, 0.25]),
                   np.array([1, 0, 0.5, 0.25], dtype=np.float32), np.array([1, 0, 0.5, 0.25], dtype=np.float16),
                   np.array([[1, 0], [0.5, 0.25]], dtype=np.float32).reshape(-1),
                   np.array([1, 9, 0, 9, 0.5, 9, 0.25, 9], dtype=np.float32)[::2]):  # not contiguous
        env = rocketgym.RocketTakeoffEnv(CONFIG)
        env.reset(seed=5)
        steps.append(env.step(action))
    env = rocketgym.RocketTakeoffEnv(CONFIG)
    env.reset(seed=5)
    steps.append(env.step(np.array([1, 0, 0, 0], dtype=np.int64) + np.array([0, 0, 0.5, 0.25])))
    for s in steps[1:]:
        np.testing.assert_array_equal(s[0], steps[0][0])
        assert s[1:4] == steps[0][1:4]
    integers = rocketgym.RocketTakeoffEnv(CONFIG)
    integers.reset(seed=5)
    ones = rocketgym.RocketTakeoffEnv(CONFIG)
    ones.reset(seed=5)
    np.testing.assert_array_equal(integers.step([1, 0, 1, 0])[0], ones.step([1.0, 0.0, 1.0, 0.0])[0])


def test_full_and_zero_duties_step_as_the_discrete_all_fire_and_idle_actions_bit_for_bit():
    for duty, mask in ((1.0, 0b1111), (0.0, 0)):
        box, discrete = rocketgym.RocketTakeoffEnv(CONFIG), rocketgym.RocketTakeoffEnv()
        box.reset(seed=11)
        discrete.reset(seed=11)
        for t in range(30):
            b, d = box.step(np.full(DUTIES, duty, dtype=np.float32)), discrete.step(mask)
            np.testing.assert_array_equal(b[0], d[0], err_msg=f"duty {duty} step {t}")
            assert b[1:4] == d[1:4] and b[4]["fired"] == d[4]["fired"], (duty, t)
            if b[2] or b[3]:
                break


@pytest.mark.parametrize("action, message", [
    ([0.5, 0.5, 0.5], r"action must have shape \(4,\) \(the action space " + SPACE + r"\), got \(3,\)"),
    (np.zeros((1, 4)), r"shape \(4,\).*got \(1, 4\)"),
    (0.5, r"shape \(4,\).*got \(\)"),
    (3, r"shape \(4,\).*got \(\)"),
    ("0.5", r"integers or floats of shape \(4,\) \(the action space " + SPACE + r"\), not dtype <U3"),
    (np.ones(4, dtype=bool), r"not dtype bool"),
    (np.ones(4, dtype=complex), r"not dtype complex128"),
    ([0.5, None, 0.5, 0.5], r"not dtype object"),
    ([0.5, [0.5], 0.5, 0.5], r"not a ragged sequence"),
    ([np.nan, 0, 0, 0], r"action\[0\] = nan is not finite: the action space " + SPACE + " takes finite values"),
    ([0, 0, np.inf, -np.inf], r"action\[2\] = inf is not finite.*; 2 values are not finite"),
    (np.array([0, 0, 0, np.nan], dtype=np.float32), r"action\[3\] = nan"),
])
def test_a_bad_action_raises_invalid_action_error_naming_the_space_and_leaves_the_state(action, message):
    env = rocketgym.RocketTakeoffEnv(CONFIG)
    env.reset(seed=2)
    env.step([0.3, 0.1, 0.2, 0.0])
    before = env._env.snapshot()
    with pytest.raises(InvalidActionError, match=message) as e:
        env.step(action)
    assert isinstance(e.value, ValueError)
    assert env._env.snapshot() == before  # nothing stepped
    env.step([0.3, 0.1, 0.2, 0.0])  # and the episode goes on


def test_finite_duties_outside_the_bounds_are_clipped_to_them():
    clipped, inside = rocketgym.RocketTakeoffEnv(CONFIG), rocketgym.RocketTakeoffEnv(CONFIG)
    clipped.reset(seed=4)
    inside.reset(seed=4)
    for t, (out, into) in enumerate([([2.0, -1.0, 0.5, 7.0], [1.0, 0.0, 0.5, 1.0]),
                                     ([-1e300, 1e300, 1e-3, 1.0 + 1e-7], [0.0, 1.0, 1e-3, 1.0]),
                                     (np.array([-3, 3, 0, 1], dtype=np.int64), [0.0, 1.0, 0.0, 1.0])]):
        a, b = clipped.step(out), inside.step(into)
        np.testing.assert_array_equal(a[0], b[0], err_msg=f"step {t}")
        assert a[1:4] == b[1:4], t


def test_a_seed_gives_the_same_episode_and_copies_step_on_alike():
    rng = np.random.default_rng(8)
    actions = random_duties(rng, (120, DUTIES))

    def run(env, seed):
        out = [env.reset(seed=seed)[0]]
        for a in actions:
            obs, r, te, tr, info = env.step(a)
            out.append((obs, r, te, tr, info["episode_return"]))
            if te or tr:
                return out
        return out

    first, again = run(rocketgym.RocketTakeoffEnv(CONFIG), 3), run(gymnasium.make(ID).unwrapped, 3)
    assert len(first) == len(again) > 10
    for x, y in zip(first[1:], again[1:]):
        np.testing.assert_array_equal(x[0], y[0])
        assert x[1:] == y[1:]
    other = run(rocketgym.RocketTakeoffEnv(CONFIG), 4)
    assert not np.array_equal(first[0], other[0])
    env = rocketgym.RocketTakeoffEnv(CONFIG)
    env.reset(seed=6)
    env.step(actions[0])
    for dup in (copy.copy(env), copy.deepcopy(env), pickle.loads(pickle.dumps(env))):
        assert dup.action_space == env.action_space
        a, b = dup.step(actions[1]), copy.deepcopy(env).step(actions[1])
        np.testing.assert_array_equal(a[0], b[0])
        assert a[1:4] == b[1:4]


def test_the_vector_env_steps_each_environment_as_a_single_one_seeded_seed_plus_i():
    n = 5
    v = gymnasium.make_vec(ID, num_envs=n, num_threads=2)
    assert isinstance(v, rocketgym.VectorEnv)
    assert v.single_action_space == gymnasium.spaces.Box(0.0, 1.0, (DUTIES,), np.float32)
    assert v.action_space == gymnasium.spaces.Box(0.0, 1.0, (n, DUTIES), np.float32)
    singles = [rocketgym.RocketTakeoffEnv(CONFIG) for _ in range(n)]
    obs, _ = v.reset(seed=20)
    for i, e in enumerate(singles):
        np.testing.assert_array_equal(obs[i], e.reset(seed=20 + i)[0])
    rng = np.random.default_rng(1)
    done = np.zeros(n, dtype=bool)
    for t in range(40):
        acts = random_duties(rng, (n, DUTIES)).astype(np.float64 if t % 2 else np.float32)
        vo, vr, vte, vtr, _ = v.step(acts)
        for i, e in enumerate(singles):
            if done[i]:
                continue
            so, sr, ste, st, _ = e.step(acts[i])
            np.testing.assert_array_equal(vo[i], so, err_msg=f"step {t} env {i}")
            assert (vr[i], vte[i], vtr[i]) == (np.float32(sr), ste, st), (t, i)
            done[i] = ste or st
    v.close()


@pytest.mark.parametrize("actions, message", [
    (np.zeros((3, 3)), r"actions must have shape \(3, 4\) \(the action space Box\(0\.0, 1\.0, \(3, 4\), float32\)\), "
                       r"got \(3, 3\)"),
    (np.zeros(4), r"shape \(3, 4\).*got \(4,\)"),
    (np.zeros((4, 3)), r"got \(4, 3\)"),
    (np.zeros((3, 4), dtype=bool), r"not dtype bool"),
    (np.array([[0, 0, 0, 0], [0, 0, np.nan, 0], [np.inf, 0, 0, 0]]),
     r"actions\[1, 2\] = nan is not finite: the action space Box\(0\.0, 1\.0, \(3, 4\), float32\) takes finite "
     r"values \(each clipped to its bounds\); 2 values are not finite"),
    (np.array([[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, -np.inf]], dtype=np.float32), r"actions\[2, 3\] = -inf"),
])
def test_the_vector_refuses_bad_actions_naming_the_first_and_steps_nothing(actions, message):
    v = rocketgym.VectorEnv(3, config=CONFIG)
    v.reset(seed=1)
    v.step(np.full((3, DUTIES), 0.5))
    before, infos = v._vec.snapshot(), v.infos_all()
    with pytest.raises(InvalidActionError, match=message):
        v.step(actions)
    assert v._vec.snapshot() == before
    for k, a in v.infos_all().items():
        np.testing.assert_array_equal(a, infos[k], err_msg=k)
    v.step(np.full((3, DUTIES), 0.5))
    v.close()


def test_the_vector_clips_finite_actions_and_copy_false_returns_its_buffers():
    a, b = rocketgym.VectorEnv(2, config=CONFIG, copy=False), rocketgym.VectorEnv(2, config=CONFIG)
    a.reset(seed=9)
    b.reset(seed=9)
    first = a.step(np.array([[5, -5, 0.5, 2], [-1, 0.25, 9, 1e300]]))
    second = b.step(np.array([[1, 0, 0.5, 1], [0, 0.25, 1, 1]], dtype=np.float32))
    for x, y in zip(first[:4], second[:4]):
        np.testing.assert_array_equal(x, y)
    again = a.step(np.zeros((2, DUTIES), dtype=np.float32))
    assert all(x is y for x, y in zip(first[:4], again[:4]))  # the same persistent buffers
    a.close()
    b.close()


@pytest.mark.skipif(not rocketgym._core.HAVE_RENDER, reason="a build without the renderer")
def test_each_plume_is_drawn_in_proportion_to_its_duty():
    env = rocketgym.RocketTakeoffEnv(CONFIG, render_mode="rgb_array", width=200, height=200)
    env.reset(seed=0)
    frames = {}
    for duty in (0.0, 0.2, 1.0):
        dup = copy.deepcopy(env)
        dup.step(np.full(DUTIES, duty))
        frames[duty] = dup.render()
    changed = {d: int((frames[d] != frames[0.0]).any(axis=-1).sum()) for d in (0.2, 1.0)}
    assert 0 < changed[0.2] < changed[1.0], changed
    # The vector draws environment i as the single environment seeded seed + i draws it.
    v = rocketgym.VectorEnv(2, config=CONFIG, render_mode="rgb_array", width=200, height=200)
    v.reset(seed=0)
    v.step(np.array([[0.0] * DUTIES, [0.2] * DUTIES]))
    one = rocketgym.RocketTakeoffEnv(CONFIG, render_mode="rgb_array", width=200, height=200)
    one.reset(seed=1)
    one.step(np.full(DUTIES, 0.2))
    np.testing.assert_array_equal(v.render_index(1), one.render())
    v.close()


def test_policies_act_in_the_box_with_float32_duties():
    pd = rocketgym.baseline_policy("pd", CONFIG)
    assert repr(pd) == "Policy(kind='pd', obs_size=18, action_dims=4)"
    env = rocketgym.RocketTakeoffEnv(CONFIG)
    obs, _ = env.reset(seed=0)
    a = pd(obs)
    assert a.dtype == np.float32 and a.shape == (DUTIES,) and env.action_space.contains(a)
    batch = pd(np.stack([obs, obs, obs]))
    assert batch.dtype == np.float32 and batch.shape == (3, DUTIES)
    np.testing.assert_array_equal(batch[1], a)
    env.step(a)
    r = rocketgym.evaluate(pd, episodes=20, seed=0)
    assert r["episodes"] == 20 and r["bound_fraction"] > rocketgym.evaluate(
        rocketgym.baseline_policy("idle", CONFIG), episodes=20, seed=0)["bound_fraction"]


def test_a_linear_policy_of_the_box_acts_with_its_scores_clipped_to_the_bounds(tmp_path):
    model = rocketgym.Model(CONFIG)
    rng = np.random.default_rng(3)
    w = rng.standard_normal((DUTIES, model.obs_size)) * 0.3
    path = rocketgym.save_linear_policy(tmp_path / "box.json", w, config=CONFIG)
    policy = rocketgym.load_policy(path)
    assert policy.model.action_space["kind"] == "box"
    env = rocketgym.RocketTakeoffEnv(CONFIG)
    obs, _ = env.reset(seed=1)
    batch = np.stack([obs, env.step(np.full(DUTIES, 0.5))[0]])
    np.testing.assert_allclose(policy(batch), np.clip(batch.astype(np.float64) @ w.T, 0, 1), rtol=1e-5, atol=1e-6)
    # A policy of the discrete task is refused by the box one, and the other way round.
    discrete = rocketgym.save_linear_policy(tmp_path / "discrete.json", w)
    with pytest.raises(rocketgym.ConfigError):
        rocketgym.load_policy(discrete, config=CONFIG)
    with pytest.raises(rocketgym.ConfigError):
        rocketgym.load_policy(path, config="builtin:takeoff")


def test_the_gimbal_angles_follow_the_commands_at_the_rate_and_are_zero_without_a_gimbal():
    # builtin:takeoff-gimbal: 5 degrees of range at 20 degrees/s, dt 0.1: 2 degrees a step at most.
    step, full = np.radians(2.0), np.radians(5.0)
    env = rocketgym.RocketTakeoffEnv(config="builtin:takeoff-gimbal")
    env.reset(seed=1)
    assert env.gimbal() == (0.0, 0.0)
    for k in range(1, 5):
        env.step(np.float32([0, 0, 0, 0, 1, 1, -0.5]))
        pitch, yaw = env.gimbal()
        assert pitch == pytest.approx(min(k * step, full), rel=1e-12)
        assert yaw == pytest.approx(-min(k * step, full / 2), rel=1e-12)
    env.close()
    v = rocketgym.VectorEnv(2, config="builtin:takeoff-gimbal")
    v.reset(seed=1)
    v.step(np.tile(np.float32([0, 0, 0, 0, 1, 1, -0.5]), (2, 1)))
    g = v.gimbals()
    assert g.shape == (2, 2) and g.dtype == np.float64
    assert np.allclose(g, [[step, -step], [step, -step]], rtol=1e-12)
    v.close()
    plain = rocketgym.VectorEnv(2)
    plain.reset(seed=1)
    assert np.array_equal(plain.gimbals(), np.zeros((2, 2)))
    plain.close()
