#!/usr/bin/env python3
"""The PD law under throttle rules: does throttling the main engine pay on a rung in air?

  VENV/bin/python bench/throttle_pd.py [--config builtin:takeoff-gusts] [--episodes 1000]
      [--seed 1000] [--rules RULE[,RULE...]] [--threads T] [--json] [--evaluate PATH | --no-check]

The library's PD baseline (rocketgym.baseline_policy("pd", config)) chooses the thrusters' mask
from each observation; a rule chooses the main engine's throttle level, and the step's action is
mask + 2**k x the level's index (k the thrusters' bits; the levels are the config's
action.throttle.levels). Each rule flies the held-out episodes of `evaluate --seed S` (episode j
resets with rocketgym.eval_seed(S, j)) and is scored as evaluate scores: the bound fraction is the
episodes' summed return over their summed bound, the failure rate 1 - the success rate.

Rules (LEVEL is a level's index, 0 the floor):
  full                 the last level throughout (what the PD baseline flies)
  levelL               level L throughout
  reactive:TILT:LEVEL  LEVEL while the observed tilt exceeds TILT rad, else the last level; the
                       tilt as the environment's, acos(cos psi cos theta), of the observed angles
  window:T0:T1:LEVEL   LEVEL for the steps starting at a time t (s) with T0 <= t < T1, else the
                       last level: an open-loop anticipation of maximum dynamic pressure

By default: full, each lower level, the reactive rules at 0.15 and 0.2 rad to each lower level,
and windows to each lower level over the second half of the flight (the default windows below),
where a vertical flight's dynamic pressure is largest: it grows all flight, to its maximum at the
end of the longest horizon, 11 s (docs/configs.md, "The ladder's ratios").
The full rule is checked against the evaluate tool's --json on the same episodes (--evaluate PATH,
else the package's evaluate, else the one on PATH; --no-check skips it): a difference is an error
(exit 1).
Output: a Markdown table (rule, throttle, bound fraction, failure rate, the failed episodes by
kind, tilt or crash, and the median time at which they ended), or --json.
"""

import argparse
import json
import math
import os
import shutil
import subprocess
import sys

import numpy as np
from gymnasium.vector import AutoresetMode

import rocketgym

EVAL_SEED = 1000  # the leaderboard's first run's evaluation seed (bench/leaderboard.py's EVAL_BASE)
EPISODES = 1000
CONFIG = "builtin:takeoff-gusts"
TILTS = (0.15, 0.2)  # rad: the reactive rules' thresholds by default
# s: the default windows (to each lower level), ending at or before the rungs' longest horizon, 11 s.
WINDOWS = ((5, 8), (6, 9), (7, 10), (8, 11), (9, 11), (6, 11), (4, 11))
MAX_EPISODES = 100000  # one vector of them at once


class Throttle:
    """The discrete throttle of a model: the thrusters' bits and the levels' values."""

    def __init__(self, model):
        space = model.action_space
        if space["kind"] != "discrete":
            raise ValueError(f"{model.label}: action.kind: the space is {space['kind']}, not discrete")
        try:
            levels = json.loads(model.source)["action"]["throttle"]["levels"]
        except (KeyError, TypeError):
            raise ValueError(f"{model.label}: action.throttle.levels: the config has no throttle levels") from None
        bits = space["dims"] - 1  # the throttle is the last dimension
        if space["count"] != len(levels) << bits or space["high"][bits] != len(levels) - 1:
            raise ValueError(f"{model.label}: action.throttle: {len(levels)} levels do not make the space's "
                             f"{space['count']} actions")
        self.bits, self.levels = bits, [float(x) for x in levels]
        self.full = len(levels) - 1


def tilt_of(model):
    """obs -> the observed tilt of each row, as the environment computes info["tilt"] from psi and theta."""
    names = list(model.obs_names)
    try:
        psi, theta = names.index("psi"), names.index("theta")
    except ValueError:
        raise ValueError(f"{model.label}: the observation has no psi or theta ({', '.join(names)})") from None

    def tilt(obs):
        c = np.cos(obs[:, psi].astype(np.float64)) * np.cos(obs[:, theta].astype(np.float64))
        return np.arccos(np.clip(c, -1.0, 1.0))

    return tilt


def number(text, what):
    try:
        x = float(text)
    except ValueError:
        raise ValueError(f"{what} must be a number, not '{text}'") from None
    if not math.isfinite(x) or x < 0:
        raise ValueError(f"{what} must be a finite number >= 0, not '{text}'")
    return x


def level_index(text, throttle, what):
    if not text.isdigit() or int(text) >= len(throttle.levels):
        raise ValueError(f"{what} must be a level's index, 0 to {throttle.full} (the levels "
                         f"{', '.join(f'{v:g}' for v in throttle.levels)}), not '{text}'")
    return int(text)


def make_rule(spec, throttle, tilt, dt):
    """A rule's spec -> (its description, levels(obs, step) -> an index per row)."""
    kind, *args = spec.split(":")
    v = throttle.levels

    def fixed(lv):
        return lambda obs, step: np.full(obs.shape[0], lv, dtype=np.int32)

    if spec == "full":
        return f"{v[throttle.full]:g} throughout", fixed(throttle.full)
    if kind.startswith("level") and not args:
        lv = level_index(kind[5:], throttle, f"rule '{spec}': L of levelL")
        return f"{v[lv]:g} throughout", fixed(lv)
    if kind == "reactive" and len(args) == 2:
        limit = number(args[0], f"rule '{spec}': TILT")
        lv = level_index(args[1], throttle, f"rule '{spec}': LEVEL")
        return (f"{v[lv]:g} while the tilt exceeds {limit:g} rad, else {v[throttle.full]:g}",
                lambda obs, step: np.where(tilt(obs) > limit, lv, throttle.full).astype(np.int32))
    if kind == "window" and len(args) == 3:
        t0, t1 = number(args[0], f"rule '{spec}': T0"), number(args[1], f"rule '{spec}': T1")
        if t1 <= t0:
            raise ValueError(f"rule '{spec}': T1 must exceed T0")
        lv = level_index(args[2], throttle, f"rule '{spec}': LEVEL")
        return (f"{v[lv]:g} from {t0:g} s to {t1:g} s, else {v[throttle.full]:g}",
                lambda obs, step: np.full(obs.shape[0], lv if t0 <= round(step * dt, 9) < t1 else throttle.full,
                                          dtype=np.int32))
    raise ValueError(f"no rule '{spec}' (full, levelL, reactive:TILT:LEVEL, window:T0:T1:LEVEL)")


def default_rules(throttle):
    lower = range(throttle.full)
    return (["full"] + [f"level{i}" for i in lower] + [f"reactive:{t:g}:{i}" for i in lower for t in TILTS]
            + [f"window:{t0:g}:{t1:g}:{i}" for i in lower for t0, t1 in WINDOWS])


def fly(model, pd, throttle, levels, episodes, seed, threads):
    """Flies the evaluation episodes under a rule; returns evaluate's statistics of them."""
    envs = rocketgym.VectorEnv(episodes, config=model, num_threads=threads, autoreset_mode=AutoresetMode.DISABLED)
    try:
        obs, _ = envs.reset(seed=[rocketgym.eval_seed(seed, j) for j in range(episodes)])
        mask = (1 << throttle.bits) - 1
        for step in range(model.max_steps + 1):
            actions = (pd(obs) & mask) + (levels(obs, step) << throttle.bits)
            obs, _, te, tr, _ = envs.step(actions)
            if (te | tr).all():
                break
        else:
            raise RuntimeError(f"episodes still running after {model.max_steps} steps")
        info = envs.infos_all()
    finally:
        envs.close()
    ret = bound = 0.0
    for r, b in zip(info["episode_return"].tolist(), info["bound"].tolist()):  # in episode order, as C sums
        ret += r
        bound += b
    failed = info["failure"] != 0
    success = int(np.count_nonzero(~failed)) / episodes
    ended = info["time"][failed]
    return {"mean_return": ret / episodes, "mean_bound": bound / episodes, "success_rate": success,
            "bound_fraction": ret / bound if bound > 0 else 0.0, "failure_rate": 1 - success,
            "failure_time_median": float(np.median(ended)) if ended.size else None,
            "failures": {rocketgym.RocketTakeoffEnv.failure_name(int(k)): int(n)
                         for k, n in zip(*np.unique(info["failure"][failed], return_counts=True))}}


def evaluate_tool(path):
    if path:
        return path
    from rocketgym import _tools

    if "evaluate" in _tools.tools():
        return _tools.tool_path("evaluate")
    return shutil.which("evaluate")


def check_full(a, full):
    """The full rule against `evaluate --baseline pd` on the same episodes: the same figures."""
    tool = evaluate_tool(a.evaluate)
    if not tool:
        raise ValueError("no evaluate tool to check the full rule against (this package has none and PATH "
                         "neither): give --evaluate PATH or --no-check")
    cmd = [tool, "--baseline", "pd", "--config", a.config, "--episodes", str(a.episodes), "--seed", str(a.seed),
           "--threads", str(a.threads), "--json"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({r.returncode}): {r.stderr.strip()}")
    ev = json.loads(r.stdout)
    for key in ("mean_return", "mean_bound", "success_rate", "bound_fraction"):
        if ev[key] != full[key]:
            raise RuntimeError(f"the full rule's {key} {full[key]!r} differs from evaluate's {ev[key]!r} "
                               f"({' '.join(cmd)})")
    return os.path.basename(tool)


def options(argv):
    ap = argparse.ArgumentParser(prog="bench/throttle_pd.py", description=__doc__.split("\n\n")[0],
                                 epilog=__doc__.split("\n\n", 2)[2] + "\nThe default windows (s): "
                                 + ", ".join(f"{t0:g} to {t1:g}" for t0, t1 in WINDOWS) + ".", formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--config", default=CONFIG, help=f"a config with a discrete throttle (default {CONFIG})")
    ap.add_argument("--episodes", type=int, default=EPISODES, help=f"held-out episodes per rule (default {EPISODES})")
    ap.add_argument("--seed", type=int, default=EVAL_SEED, help=f"evaluate's --seed (default {EVAL_SEED})")
    ap.add_argument("--rules", help="RULE[,RULE...] (default: the list above)")
    ap.add_argument("--threads", type=int, default=1, help="threads stepping the episodes (default 1)")
    ap.add_argument("--json", action="store_true", help="print a JSON object instead of the table")
    ap.add_argument("--evaluate", metavar="PATH", help="the evaluate tool to check the full rule against")
    ap.add_argument("--no-check", action="store_true", help="do not check the full rule against evaluate")
    a = ap.parse_args(argv)
    if not 1 <= a.episodes <= MAX_EPISODES:
        ap.error(f"--episodes must be 1 to {MAX_EPISODES}")
    if not 0 <= a.seed < 2**64:
        ap.error("--seed must be 0 to 2**64 - 1")
    if not 1 <= a.threads <= rocketgym._core.MAX_THREADS:
        ap.error(f"--threads must be 1 to {rocketgym._core.MAX_THREADS}")
    if a.no_check and a.evaluate:
        ap.error("--evaluate and --no-check exclude each other")
    return ap, a


def main(argv=None):
    ap, a = options(argv)
    try:
        model = rocketgym.Model(a.config)
        throttle = Throttle(model)
        tilt = tilt_of(model)
        specs = a.rules.split(",") if a.rules else default_rules(throttle)
        rules = [(s, *make_rule(s, throttle, tilt, model.dt)) for s in specs]
    except (rocketgym.ConfigError, ValueError) as e:
        ap.error(str(e))
    pd = rocketgym.baseline_policy("pd", model)
    try:
        rows = [dict(rule=s, throttle=d, **fly(model, pd, throttle, f, a.episodes, a.seed, a.threads))
                for s, d, f in rules]
        checked = None
        full = next((r for r in rows if r["rule"] == "full"), None)
        if full and not a.no_check:
            checked = check_full(a, full)
    except (RuntimeError, ValueError, OSError) as e:
        sys.stderr.write(f"bench/throttle_pd.py: {e}\n")
        return 1
    if a.json:
        print(json.dumps({"config": a.config, "episodes": a.episodes, "seed": a.seed, "levels": throttle.levels,
                          "checked_against": checked, "rules": rows}, indent=1))
        return 0
    print(f"PD law on {a.config}, {a.episodes} held-out episodes of evaluate --seed {a.seed}; levels "
          f"{', '.join(f'{v:g}' for v in throttle.levels)}"
          + (f"; the full rule equals {checked} --baseline pd" if checked else "") + "\n")
    print("| rule | throttle | bound fraction | failure rate | failures | failures' median end (s) |\n"
          "| --- | --- | --- | --- | --- | --- |")
    for r in rows:
        end = "-" if r["failure_time_median"] is None else f"{r['failure_time_median']:.1f}"
        kinds = ", ".join(f"{n} {k}" for k, n in r["failures"].items()) or "-"
        print(f"| `{r['rule']}` | {r['throttle']} | {r['bound_fraction']:.4f} | {r['failure_rate']:.4f} | {kinds} | {end} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
