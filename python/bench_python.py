#!/usr/bin/python3
"""Speed of the Python bindings against the C library in the same run (not a test).

  ROCKETGYM_LIBRARY=build/lib/librocketgym.so /usr/bin/python3 python/bench_python.py [--envs 1024]
      [--steps 4000000] [--single-steps 500000] [--threads 1] [--bench build/bin/bench] [--json]

Measures, under uniformly random actions drawn before timing:
  c_vec       rg_vec_step called in a ctypes loop over preallocated buffers (the C figure);
  py_vec      rocketgym.VectorEnv(envs).step over the same number of environment steps;
  py_single   rocketgym.RocketTakeoffEnv().step (with reset at episode ends);
and, when the bench tool is found (--bench, or next to the library), its --json figure.
"""

import argparse
import ctypes
import json
import os
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rocketgym  # noqa: E402
from rocketgym import _lib  # noqa: E402


def c_vec(envs, steps, threads, actions):
    lib = _lib.get()
    m = rocketgym.Model()
    v = ctypes.c_void_p()
    err = _lib.errbuf()
    _lib.check(lib.rg_vec_create(m.handle, envs, threads, ctypes.byref(v), err, _lib.ERRLEN), err)
    obs = np.zeros((envs, m.obs_size), np.float32)
    rew = np.zeros(envs, np.float32)
    te = np.zeros(envs, np.uint8)
    tr = np.zeros(envs, np.uint8)
    p_obs, p_rew, p_te, p_tr = obs.ctypes.data, rew.ctypes.data, te.ctypes.data, tr.ctypes.data
    p_act = [a.ctypes.data for a in actions]
    lib.rg_vec_reset(v, 1, p_obs)
    step = lib.rg_vec_step
    iters = max(1, steps // envs)
    t = time.perf_counter()
    for k in range(iters):
        step(v, p_act[k % len(p_act)], p_obs, p_rew, p_te, p_tr)
    dt = time.perf_counter() - t
    lib.rg_vec_free(v)
    return iters * envs / dt


def py_vec(envs, steps, threads, actions):
    env = rocketgym.VectorEnv(envs, num_threads=threads)
    env.reset(seed=1)
    step = env.step
    iters = max(1, steps // envs)
    t = time.perf_counter()
    for k in range(iters):
        step(actions[k % len(actions)])
    dt = time.perf_counter() - t
    env.close()
    return iters * envs / dt


def py_single(steps):
    env = rocketgym.RocketTakeoffEnv()
    env.reset(seed=1)
    acts = np.random.default_rng(1).integers(0, env.action_space.n, size=4096).tolist()
    step, reset = env.step, env.reset
    t = time.perf_counter()
    for k in range(steps):
        _, _, te, tr, _ = step(acts[k & 4095])
        if te or tr:
            reset()
    dt = time.perf_counter() - t
    env.close()
    return steps / dt


def bench_tool(path, envs, threads):
    if not path or not os.path.exists(path):
        return None
    out = subprocess.run([path, "--envs", str(envs), "--threads", str(threads), "--steps", "5000000", "--json"],
                         capture_output=True, text=True, check=True).stdout
    return json.loads(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--envs", type=int, default=1024)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--steps", type=int, default=4_000_000, help="vector environment steps per measurement")
    ap.add_argument("--single-steps", type=int, default=500_000)
    ap.add_argument("--repeat", type=int, default=3, help="best of this many runs")
    ap.add_argument("--bench", default=None, help="path of the C bench tool (default: ../bin/bench of the library)")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()

    n = rocketgym.Model().action_count
    rng = np.random.default_rng(1)
    actions = [rng.integers(0, n, size=args.envs).astype(np.int32) for _ in range(64)]
    c = max(c_vec(args.envs, args.steps, args.threads, actions) for _ in range(args.repeat))
    p = max(py_vec(args.envs, args.steps, args.threads, actions) for _ in range(args.repeat))
    s = max(py_single(args.single_steps) for _ in range(args.repeat))
    tool = args.bench or os.path.join(os.path.dirname(os.path.dirname(rocketgym.library_path())), "bin", "bench")
    b = bench_tool(tool, args.envs, args.threads)
    r = {
        "envs": args.envs,
        "threads": args.threads,
        "c_vec_steps_per_second": round(c),
        "py_vec_steps_per_second": round(p),
        "py_vec_over_c_vec": round(p / c, 4),
        "py_single_steps_per_second": round(s),
    }
    if b:
        r["bench_tool_steps_per_second"] = b["steps_per_second"]
        r["bench_tool_single_steps_per_second"] = b["single_steps_per_second"]
        r["py_vec_over_bench_tool"] = round(p / b["steps_per_second"], 4)
    if args.json:
        print(json.dumps(r))
    else:
        for k, v in r.items():
            print(f"{k:36s} {v}")


if __name__ == "__main__":
    main()
