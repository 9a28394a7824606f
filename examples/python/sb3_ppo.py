#!/usr/bin/env python3
"""Train Stable-Baselines3's PPO on the take-off task and report its held-out bound fraction.

  pip install ".[sb3]"        # stable-baselines3 and torch (a large download; not needed by CI)
  python examples/python/sb3_ppo.py [--timesteps 300000] [--envs 8] [--seed 0] [--episodes 1000]
      [--config builtin:takeoff] [--compare runs/linear-0/policy.json]

PPO ("MlpPolicy", SB3's defaults) learns from gymnasium.make("RocketTakeoff-v0") environments in
SB3's DummyVecEnv, with observations and rewards normalized by SB3's VecNormalize (the RL Zoo's
practice for such tasks; --no-normalize learns from the raw ones). The held-out evaluation flies the greedy policy on the evaluation seeds
rocketgym.eval_seed(seed, j), j < episodes -- the seeds `rocketgym.evaluate` and the `evaluate`
tool fly -- and reports the bound fraction sum(returns) / sum(bounds) as they do. With --compare,
a rocketgym policy file (from `train`) is evaluated on the same seeds. The last line printed is
JSON.
"""

import argparse
import json
import time

import gymnasium
import numpy as np

import rocketgym

try:
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import VecNormalize
except ImportError:
    raise SystemExit("sb3_ppo.py: needs stable-baselines3 (pip install \"rocketgym[sb3]\")") from None


def held_out(model, config, seed, episodes, normalize=None):
    """Bound fraction and mean return of model's greedy actions on the evaluation seeds
    (observations normalized by normalize's frozen statistics, when given)."""
    env = rocketgym.RocketTakeoffEnv(config)
    returns, bounds = [], []
    for j in range(episodes):
        obs, info = env.reset(seed=rocketgym.eval_seed(seed, j))
        done = False
        while not done:
            action, _ = model.predict(normalize.normalize_obs(obs) if normalize else obs, deterministic=True)
            obs, _, terminated, truncated, info = env.step(int(action))
            done = terminated or truncated
        returns.append(info["episode_return"])
        bounds.append(info["bound"])
    return sum(returns) / sum(bounds), float(np.mean(returns))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--timesteps", type=int, default=300_000, help="environment steps of training")
    ap.add_argument("--envs", type=int, default=8, help="environments PPO collects from")
    ap.add_argument("--seed", type=int, default=0, help="training seed; also the evaluation seeds' seed")
    ap.add_argument("--episodes", type=int, default=1000, help="held-out evaluation episodes")
    ap.add_argument("--config", default="builtin:takeoff", help="the task (a config path or builtin:NAME)")
    ap.add_argument("--compare", metavar="POLICY", help="a rocketgym policy file to evaluate on the same seeds")
    ap.add_argument("--torch-threads", type=int, default=1, help="torch's intra-op threads (default 1)")
    ap.add_argument("--no-normalize", action="store_true",
                    help="learn from raw observations and rewards (default: SB3's VecNormalize, as the RL Zoo does)")
    args = ap.parse_args()
    import torch

    torch.set_num_threads(args.torch_threads)

    venv = make_vec_env("RocketTakeoff-v0", n_envs=args.envs, seed=args.seed, env_kwargs={"config": args.config, "render_mode": None})
    if not args.no_normalize:
        venv = VecNormalize(venv, gamma=0.99)
    model = PPO("MlpPolicy", venv, seed=args.seed, device="cpu", verbose=0)
    t, cpu = time.perf_counter(), time.process_time()
    model.learn(total_timesteps=args.timesteps)
    train_s, train_cpu = time.perf_counter() - t, time.process_time() - cpu
    normalize = None
    if not args.no_normalize:
        venv.training = False  # frozen statistics for the evaluation
        normalize = venv
    fraction, mean_return = held_out(model, args.config, args.seed, args.episodes, normalize)
    result = {"agent": "sb3-ppo", "timesteps": args.timesteps, "train_seconds": round(train_s, 1),
              "train_cpu_seconds": round(train_cpu, 1),
              "bound_fraction": fraction, "mean_return": mean_return, "episodes": args.episodes, "seed": args.seed,
              "config": args.config, "normalize": not args.no_normalize, "gymnasium": gymnasium.__version__}
    if args.compare:
        r = rocketgym.evaluate(args.compare, episodes=args.episodes, seed=args.seed, config=args.config)
        result["compare"] = {"policy": args.compare, "bound_fraction": r["bound_fraction"],
                             "mean_return": r["mean_return"]}
    print(json.dumps(result))


if __name__ == "__main__":
    main()
