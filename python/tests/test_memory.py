"""No memory growth over a million steps, nor over many environments made, copied and closed."""

import copy
import gc
import pickle

import numpy as np
import pytest

import rocketgym


def rss_kb():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    pytest.skip("no VmRSS in /proc/self/status")


def test_a_million_single_env_steps_keep_rss_flat():
    env = rocketgym.RocketTakeoffEnv()
    env.reset(seed=0)
    acts = np.random.default_rng(0).integers(0, 16, size=1000).tolist()
    step, reset = env.step, env.reset

    def run(n):
        for k in range(n):
            _, _, te, tr, _ = step(acts[k % 1000])
            if te or tr:
                reset()

    run(50_000)  # warm up allocator pools
    gc.collect()
    before = rss_kb()
    run(1_000_000)
    gc.collect()
    growth = rss_kb() - before
    env.close()
    # One leaked observation or info dict per step would be > 50 MB.
    assert growth < 4096, f"RSS grew by {growth} kB over 1e6 steps"


@pytest.mark.parametrize("copy_arrays", [True, False])
def test_a_million_vector_env_steps_keep_rss_flat(copy_arrays):
    v = rocketgym.VectorEnv(1000, copy=copy_arrays, max_episode_steps=40)  # episode ends: infos every step
    v.reset(seed=0)
    acts = [np.random.default_rng(i).integers(0, 16, size=1000).astype(np.int32) for i in range(8)]
    for k in range(50):
        v.step(acts[k % 8])
    gc.collect()
    before = rss_kb()
    for k in range(1000):  # 1e6 environment steps
        v.step(acts[k % 8])
    gc.collect()
    growth = rss_kb() - before
    v.close()
    assert growth < 2048, f"RSS grew by {growth} kB over 1e6 vector steps"


def test_create_copy_step_close_cycles_keep_rss_flat():
    model = rocketgym.Model()

    def cycle(n):
        for i in range(n):
            e = rocketgym.RocketTakeoffEnv(model)
            e.reset(seed=i)
            e.step(0)
            d = copy.deepcopy(e) if i % 3 else pickle.loads(pickle.dumps(e))
            d.step(1)
            if i % 2:
                e.close()
            v = rocketgym.VectorEnv(8, model, num_threads=2 if i % 10 == 0 else 1)
            v.reset(seed=i)
            v.step(np.zeros(8, dtype=np.int32))
            c = copy.copy(v) if i % 2 else pickle.loads(pickle.dumps(v))
            c.step(np.ones(8, dtype=np.int32))
            c.close()
            del e, d, v  # the unclosed ones are freed by the garbage collector
            if i % 20 == 0:
                with pytest.raises(rocketgym.ConfigError):
                    rocketgym.Model({"rocket": {"mass": -1}})

    cycle(200)
    gc.collect()
    before = rss_kb()
    cycle(2000)
    gc.collect()
    growth = rss_kb() - before
    assert growth < 4096, f"RSS grew by {growth} kB over 2000 create/copy/close cycles"
