#!/usr/bin/python3
"""Train a linear policy for the take-off task by augmented random search, in pure numpy over
rocketgym.VectorEnv, and report the bound fraction it reaches on held-out episodes.

The policy is the library's linear kind: action bit b (thruster action_engines[b]) fires when
score_b = sum_j W[b, j] (obs_j - mean_j) / std_j > 0, so action = sum_b [score_b > 0] 2^b.
Each iteration evaluates W +- noise * delta_k for `directions` random delta_k, every candidate on
the same `episodes` fresh training episodes (common random numbers), all candidates together in one
VectorEnv of 2 * directions * episodes environments, and steps W along the best directions
(Mania et al. 2018, ARS V1-t). Fitness is the batch's return over its bound (the same episodes for
every candidate, so the bounds cancel in the ranking); the bound of each episode comes from
info["bound"] of a single environment's reset.

  python3 examples/python/random_search.py [--iterations 60] [--save policy.json]

(with the package installed: python3 -m pip install .). With --save the policy is written as a
rocketgym policy file (load_policy, the evaluate tool). The last line printed is JSON:
{"bound_fraction": ..., "mean_return": ..., ...} of the held-out evaluation by rocketgym.evaluate.
"""

import argparse
import json
import os
import tempfile
import time

import numpy as np

import rocketgym


def act(W, z, bitval):
    """Actions of candidates W (C, bits, d) on normalized observations z (C, E, d)."""
    return ((z @ W.transpose(0, 2, 1)) > 0) @ bitval


def rollout_returns(envs, W, mean, std, seeds, bitval):
    """Returns (C,) summed first-episode returns of the C candidates, each on the same seeds."""
    C, E = W.shape[0], len(seeds)
    obs, _ = envs.reset(seed=[int(s) for s in seeds] * C)
    total = np.zeros(C * E)
    done = np.zeros(C * E, dtype=bool)
    actions = np.zeros(C * E, dtype=np.int32)
    while not done.all():
        z = ((obs - mean) / std).reshape(C, E, -1)
        actions[:] = act(W, z, bitval).reshape(-1)
        obs, rew, term, trunc, _ = envs.step(actions)
        total += np.where(done, 0.0, rew)
        done |= term | trunc
    return total.reshape(C, E).sum(axis=1)


def bounds_of(probe, seeds):
    return sum(probe.reset(seed=int(s))[1]["bound"] for s in seeds)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", default=None, help="config path or builtin:NAME (default builtin:takeoff)")
    ap.add_argument("--iterations", type=int, default=60)
    ap.add_argument("--directions", type=int, default=16, help="random directions per iteration")
    ap.add_argument("--top", type=int, default=8, help="best directions used in the update")
    ap.add_argument("--episodes", type=int, default=32, help="training episodes per candidate per iteration")
    ap.add_argument("--step-size", type=float, default=0.05)
    ap.add_argument("--noise", type=float, default=0.1)
    ap.add_argument("--eval-episodes", type=int, default=500)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--save", default=None, metavar="FILE", help="write the trained policy file")
    args = ap.parse_args()
    t0 = time.perf_counter()
    rng = np.random.default_rng(args.seed)
    K, E = args.directions, args.episodes
    top = max(1, min(args.top, K))
    envs = rocketgym.VectorEnv(2 * K * E, args.config, num_threads=args.threads)
    probe = rocketgym.RocketTakeoffEnv(envs.model)
    bits, d = envs.model.action_bits, envs.model.obs_size
    bitval = 1 << np.arange(bits)

    # Observation normalization from episodes under random actions.
    obs, _ = envs.reset(seed=args.seed * 1_000_003 + 10**9)
    envs.action_space.seed(args.seed)  # reproducible: the same --seed trains the same policy
    batch = [obs.copy()]
    for _ in range(60):
        obs, *_ = envs.step(envs.action_space.sample())
        batch.append(obs.copy())
    batch = np.concatenate(batch)
    mean = batch.mean(axis=0)
    std = np.maximum(batch.std(axis=0), 1e-3)
    # Elements that stay constant (e.g. a budget never spent) are left un-normalized.
    mean[batch.std(axis=0) < 1e-6] = 0.0

    W = np.zeros((bits, d))
    next_seed = args.seed * 1_000_003
    for it in range(args.iterations):
        seeds = np.arange(next_seed, next_seed + E, dtype=np.uint64)
        next_seed += E
        delta = rng.standard_normal((K, bits, d))
        cand = np.concatenate([W + args.noise * delta, W - args.noise * delta])
        R = rollout_returns(envs, cand, mean, std, seeds, bitval)
        rp, rm = R[:K], R[K:]
        best = np.argsort(-np.maximum(rp, rm))[:top]
        sigma = np.concatenate([rp[best], rm[best]]).std() or 1.0
        W = W + args.step_size / (top * sigma) * np.tensordot(rp[best] - rm[best], delta[best], axes=1)
        if it % 10 == 0 or it == args.iterations - 1:
            frac = 0.5 * (rp.mean() + rm.mean()) / bounds_of(probe, seeds)
            print(f"iteration {it:4d}  candidates' bound fraction {frac:.3f}  ({time.perf_counter() - t0:.1f} s)",
                  flush=True)
    envs.close()

    # Held-out evaluation by the library's evaluate, on the policy file.
    with tempfile.TemporaryDirectory() as tmp:
        path = args.save or os.path.join(tmp, "policy.json")
        rocketgym.save_linear_policy(path, W, mean, std, envs.model)
        result = rocketgym.evaluate(path, args.eval_episodes, seed=args.seed, threads=args.threads)
    result["seconds"] = round(time.perf_counter() - t0, 2)
    print(f"held-out bound fraction {result['bound_fraction']:.4f} over {result['episodes']} episodes "
          f"(success rate {result['success_rate']:.3f})")
    print(json.dumps(result))


if __name__ == "__main__":
    main()
