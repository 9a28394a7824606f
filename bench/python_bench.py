#!/usr/bin/env python3
"""Speed of the Python package against Gymnasium's CartPole, in one run (a benchmark, not a test).

  VENV/bin/python bench/python_bench.py [--envs 1024] [--vec-steps 4000000] [--single-steps 300000]
      [--repeats 5] [--json]

Run it with the interpreter of a virtual environment where rocketgym is pip-installed (see
.ci/python-test). Each figure is the median of --repeats runs, in environment steps per second,
with actions drawn before timing:
  single          RocketTakeoffEnv().step, its info dict included (reset at episode ends)
  single_made     the same through gymnasium.make (PassiveEnvChecker, OrderEnforcing, TimeLimit)
  cartpole        gymnasium's pure-Python CartPoleEnv().step, and cartpole_made through make
  vec_copy        VectorEnv(envs).step with the defaults (copy=True: new arrays, infos)
  vec_nocopy      VectorEnv(envs, copy=False).step (the persistent buffers)
  cartpole_vec    gymnasium's numpy CartPoleVectorEnv(envs).step
"""

import argparse
import json
import statistics
import time

import gymnasium
import numpy as np
from gymnasium.envs.classic_control.cartpole import CartPoleEnv, CartPoleVectorEnv

import rocketgym


def single(env, actions):
    env.reset(seed=0)
    step, reset = env.step, env.reset
    t = time.perf_counter()
    for a in actions:
        _, _, te, tr, _ = step(a)
        if te or tr:
            reset()
    return len(actions) / (time.perf_counter() - t)


def vector(env, actions):
    env.reset(seed=0)
    step = env.step
    t = time.perf_counter()
    for a in actions:
        step(a)
    return len(actions) * env.num_envs / (time.perf_counter() - t)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--envs", type=int, default=1024)
    ap.add_argument("--vec-steps", type=int, default=4_000_000)
    ap.add_argument("--single-steps", type=int, default=300_000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    args = ap.parse_args()
    rng = np.random.default_rng(0)
    n_rocket = rocketgym.Model().action_count
    single_rocket = [int(a) for a in rng.integers(0, n_rocket, args.single_steps)]
    single_cart = [int(a) for a in rng.integers(0, 2, args.single_steps)]
    iters = max(1, args.vec_steps // args.envs)
    vec_rocket = [rng.integers(0, n_rocket, args.envs).astype(np.int32) for _ in range(64)] * (iters // 64 + 1)
    vec_cart = [rng.integers(0, 2, args.envs) for _ in range(64)] * (iters // 64 + 1)
    vec_rocket, vec_cart = vec_rocket[:iters], vec_cart[:iters]

    cases = {
        "single": lambda: single(rocketgym.RocketTakeoffEnv(), single_rocket),
        "cartpole": lambda: single(CartPoleEnv(), single_cart),
        "single_made": lambda: single(gymnasium.make("RocketTakeoff-v0"), single_rocket),
        "cartpole_made": lambda: single(gymnasium.make("CartPole-v1"), single_cart),
        "vec_copy": lambda: vector(rocketgym.VectorEnv(args.envs), vec_rocket),
        "vec_nocopy": lambda: vector(rocketgym.VectorEnv(args.envs, copy=False), vec_rocket),
        "cartpole_vec": lambda: vector(CartPoleVectorEnv(num_envs=args.envs), vec_cart),
    }
    runs = {k: [] for k in cases}
    for _ in range(args.repeats):  # interleaved, so a slow minute slows every case alike
        for k, f in cases.items():
            runs[k].append(f())
    med = {k: statistics.median(v) for k, v in runs.items()}
    ratios = {
        "single_over_cartpole": med["single"] / med["cartpole"],
        "single_made_over_cartpole_made": med["single_made"] / med["cartpole_made"],
        "vec_copy_over_cartpole_vec": med["vec_copy"] / med["cartpole_vec"],
        "vec_nocopy_over_cartpole_vec": med["vec_nocopy"] / med["cartpole_vec"],
    }
    if args.json:
        print(json.dumps({"steps_per_s": med, "ratios": ratios, "envs": args.envs, "repeats": args.repeats}))
        return
    for k, v in med.items():
        print(f"{k:14s} {v / 1e6:9.3f} M steps/s")
    for k, v in ratios.items():
        print(f"{k:32s} {v:7.2f}x")


if __name__ == "__main__":
    main()
