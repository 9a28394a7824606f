"""render_mode="rgb_array": frames from the C renderer, in RocketTakeoffEnv, VectorEnv and
through Gymnasium's RecordVideo."""

import copy
import os
import pickle

import gymnasium
import numpy as np
import pytest

import rocketgym

ID = "RocketTakeoff-v0"


def test_rgb_array_is_in_the_metadata_with_render_fps_one_over_dt():
    env = rocketgym.RocketTakeoffEnv(render_mode="rgb_array")
    assert "rgb_array" in env.metadata["render_modes"]
    assert env.metadata["render_fps"] == pytest.approx(1.0 / env.model.dt)
    assert "rgb_array" in rocketgym.VectorEnv.metadata["render_modes"]


def test_frame_is_uint8_height_width_3_and_the_same_state_gives_the_same_bytes():
    a = rocketgym.RocketTakeoffEnv(render_mode="rgb_array", width=160, height=120)
    b = rocketgym.RocketTakeoffEnv(render_mode="rgb_array", width=160, height=120)
    a.reset(seed=5)
    b.reset(seed=5)
    fa, fb = a.render(), b.render()
    assert fa.dtype == np.uint8 and fa.shape == (120, 160, 3)
    assert np.array_equal(fa, fb)
    for _ in range(10):
        a.step(0b0101)
    moved = a.render()
    assert not np.array_equal(moved, fa)  # a different state, a different frame
    assert np.array_equal(a.render(), moved)  # rendering changes nothing
    # A frame is not all one colour: the rocket, the sky and the text are there.
    assert len(np.unique(moved.reshape(-1, 3), axis=0)) > 5


def test_render_before_reset_and_bad_sizes_are_clear_errors():
    env = rocketgym.RocketTakeoffEnv(render_mode="rgb_array")
    with pytest.raises(rocketgym.StateError, match=r"^render\(\) before reset\(\): call reset\(\) first$"):
        env.render()
    envs = rocketgym.VectorEnv(2, render_mode="rgb_array")
    with pytest.raises(rocketgym.StateError, match=r"^render\(\) before reset\(\): call reset\(\) first$"):
        envs.render()
    with pytest.raises(rocketgym.StateError, match=r"^render\(\) before reset\(\)"):
        envs.render_index(1)
    envs.close()
    for bad in (0, 31, 4097, 2**40):
        with pytest.raises(ValueError):
            rocketgym.RocketTakeoffEnv(render_mode="rgb_array", width=bad)
    with pytest.raises(TypeError):
        rocketgym.RocketTakeoffEnv(render_mode="rgb_array", height=100.0)


def test_vector_render_index_i_equals_a_single_env_seeded_seed_plus_i():
    envs = rocketgym.VectorEnv(4, render_mode="rgb_array", width=96, height=96)
    envs.reset(seed=40)
    actions = np.array([0, 1, 2, 3], dtype=np.int32)
    singles = [rocketgym.RocketTakeoffEnv(render_mode="rgb_array", width=96, height=96) for _ in range(4)]
    for i, s in enumerate(singles):
        s.reset(seed=40 + i)
    for _ in range(7):
        envs.step(actions)
        for i, s in enumerate(singles):
            s.step(int(actions[i]))
    frames = envs.render()
    assert len(frames) == 4
    for i, s in enumerate(singles):
        assert np.array_equal(envs.render_index(i), s.render())
        assert np.array_equal(frames[i], s.render())
    with pytest.raises(ValueError):
        envs.render_index(4)
    assert rocketgym.VectorEnv(2).render() is None  # no render_mode: nothing drawn


def test_copies_and_pickles_keep_the_render_settings_and_draw_the_same_frame():
    env = rocketgym.RocketTakeoffEnv(render_mode="rgb_array", width=64, height=80)
    env.reset(seed=9)
    env.step(3)
    for other in (copy.copy(env), copy.deepcopy(env), pickle.loads(pickle.dumps(env))):
        assert (other.render_mode, other.width, other.height) == ("rgb_array", 64, 80)
        assert np.array_equal(other.render(), env.render())


def test_record_video_writes_a_playable_video_of_steps_plus_one_frames(tmp_path):
    imageio = pytest.importorskip("imageio")  # installed with moviepy (python/requirements-test.txt)
    pytest.importorskip("moviepy")
    env = gymnasium.wrappers.RecordVideo(gymnasium.make(ID, render_mode="rgb_array"), str(tmp_path),
                                         episode_trigger=lambda e: True)
    env.reset(seed=3)
    steps, done = 0, False
    while not done:
        _, _, terminated, truncated, _ = env.step(0)
        steps += 1
        done = terminated or truncated
    last_frame = env.unwrapped.render()
    assert len(env.recorded_frames) == steps + 1  # one at reset, one per step
    assert np.array_equal(env.recorded_frames[-1], last_frame)
    reset_frame = env.recorded_frames[0].astype(np.int16)
    env.close()
    videos = [f for f in os.listdir(tmp_path) if f.endswith(".mp4")]
    assert videos == ["rl-video-episode-0.mp4"]
    reader = imageio.get_reader(str(tmp_path / videos[0]))
    meta = reader.get_meta_data()
    frames = [f.astype(np.int16) for f in reader]
    assert meta["fps"] == pytest.approx(10.0) and meta["size"] == (400, 400)
    # moviepy 2.2's writer drops the clip's last frame; every other frame is there, in order.
    assert len(frames) in (steps, steps + 1)
    # Lossy, but the first decoded frame is the reset frame: nearer to it than the last one is.
    near, far = np.abs(frames[0] - reset_frame).mean(), np.abs(frames[-1] - reset_frame).mean()
    assert near < 3.0 and far > near, (near, far)
