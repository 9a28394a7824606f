"""The leaderboard's deep-RL rows (bench/leaderboard.sh --deep): Stable-Baselines3's agents on
every form of every rung, run by bench/deeprl.py, --deep-parallel runs at a time, resumable.

A rung's forms are its Gymnasium id and its continuous form's where the rocketgym package
registers it (evaluate --list-tasks --json: "id" and "continuous_id", RocketTakeoffHard-v0 and
RocketTakeoffHardContinuous-v0). On each form, each algorithm of deeprl.ALGOS that learns on
its action space (PPO on every form, SAC on the Box ones): the agent named after the algorithm
and the form's suffix (ppo; ppo-continuous and sac-continuous on a form ...Continuous-v0).

Run k trains with seed k and evaluates on the C runs' episodes, `evaluate --seed EVAL_BASE + k
--episodes EVAL_EPISODES`, into RESULTS/RUNG/AGENT/train-k (the model, its normalization, SB3's
log; deeprl.py's messages beside it in train-k.log). Its result RESULTS/RUNG/AGENT/run-k.json, in
the C runs' format, is written atomically once the run has finished: a run whose result exists
is skipped, and a run killed halfway leaves no result, so it is made again from the start. The
agent's runs share RESULTS/RUNG/AGENT/deep-settings.json (budget, set-up, evaluation), written
before its first run and checked before every later one.
"""

import concurrent.futures
import json
import os
import shlex
import subprocess
import sys
import threading
import time

import deeprl
import leaderboard

HERE = os.path.dirname(os.path.abspath(__file__))
RUNNER = os.path.join(HERE, "deeprl.py")


def stem(env_id):
    """A Gymnasium id's name, without its version: RocketTakeoffHard of RocketTakeoffHard-v0."""
    return env_id.rsplit("-v", 1)[0]


def forms(every, registry):
    """{rung name: its Gymnasium ids, its own first} for every rung of the ladder (every: the
    rungs of evaluate --list-tasks --json, each a dict with "name", "id" and "continuous_id"): the
    rung's own, and its continuous form's where the rocketgym package registers it in registry
    (id -> spec)."""
    def registered(env_id):
        return env_id in registry and str(registry[env_id].entry_point).startswith("rocketgym.")

    return {r["name"]: [r["id"]] + ([r["continuous_id"]] if registered(r.get("continuous_id")) else [])
            for r in every}


def agent_name(algo, rung_id, env_id):
    """ppo on RocketTakeoff-v0; ppo-continuous on RocketTakeoffContinuous-v0."""
    suffix = stem(env_id)[len(stem(rung_id)):]
    return f"{algo}-{suffix.lower()}" if suffix else algo


def plan(rungs, every, registry, space_of=deeprl.action_space):
    """The deep agents on rungs (of every, the whole ladder), in order: [{"agent", "algo", "env",
    "rung"}], one per (rung, form, algorithm)."""
    out = []
    by = forms(every, registry)
    for r in rungs:
        for env_id in by[r["name"]]:
            for algo in deeprl.algos_for(space_of(env_id)):
                out.append({"agent": agent_name(algo, r["id"], env_id), "algo": algo, "env": env_id, "rung": r["name"]})
    return out


# Beside each deep agent's runs on a rung, RESULTS/RUNG/AGENT/SETTINGS: what they share.
SETTINGS = "deep-settings.json"


def settings(a, job):
    """What job's runs share (its SETTINGS): its form, algorithm and set-up, budget and evaluation."""
    algo = deeprl.ALGOS[job["algo"]]
    return {"env": job["env"], "algo": job["algo"], "class": algo["class"], "n_envs": algo["n_envs"],
            "timesteps": a.deep_timesteps[job["algo"]], "eval_episodes": a.eval_episodes, "eval_base": a.eval_base,
            "gamma": deeprl.GAMMA}


def check(a, jobs):
    """Each deep agent's runs on a rung are of one set of settings, kept beside them: another set
    is refused, not mixed, and so are runs without one. An agent's settings are its own, so one
    algorithm's budget changes by moving its agents' directories aside; the others' runs stay."""
    for job in jobs:
        here = os.path.join(a.results, job["rung"], job["agent"])
        path = os.path.join(here, SETTINGS)
        if not os.path.exists(path) and os.path.isdir(here) and any(n.startswith("run-") for n in os.listdir(here)):
            sys.exit(f"leaderboard: {here} holds runs without their {SETTINGS}: move it aside, or give another --results")
        os.makedirs(here, exist_ok=True)
        leaderboard.pin(path, settings(a, job), "move it aside, or give another --results")


def command(a, job, train_seed, eval_seed, run_name):
    """The command of a deep run, and its directory."""
    run_dir = os.path.join(a.results, job["rung"], job["agent"], run_name)
    return [sys.executable, RUNNER, "--env", job["env"], "--algo", job["algo"], "--timesteps", str(a.deep_timesteps[job["algo"]]),
            "--seed", train_seed, "--eval-seed", eval_seed, "--eval-episodes", str(a.eval_episodes),
            "--out", run_dir], run_dir


def shown(cmd, a):
    """A deep run's command as the leaderboard prints it: bench/deeprl.py run from the repository
    root by the environment's python, its directory relative to the results, the shell loop's seed
    expressions ($s) left for the shell."""
    out = []
    for w in cmd[1:]:
        if w == RUNNER:
            w = os.path.relpath(w, os.path.dirname(HERE))
        elif w.startswith(a.results + os.sep):
            w = os.path.relpath(w, a.results)
        out.append(w if "$" in w else shlex.quote(w))
    return " ".join(out)


def loop_command(a, job):
    cmd, _ = command(a, job, "$s", f"$(({a.eval_base} + s))", "train-$s")
    return f"for s in $(seq 0 {a.deep_runs - 1}); do {shown(cmd, a)}; done"


def result_path(a, job, k):
    return os.path.join(a.results, job["rung"], job["agent"], f"run-{k}.json")


def pending(a, jobs):
    """The (job, k) of the runs without a result, in order."""
    return [(job, k) for job in jobs for k in range(a.deep_runs) if not os.path.exists(result_path(a, job, k))]


def say(line):
    """line on stderr in one write, whole beside the other runs' (print writes its end apart)."""
    sys.stderr.write(line + "\n")
    sys.stderr.flush()


def fly_one(a, job, k, write_atomic):
    """Makes run k of job's result; returns None, or what went wrong."""
    cmd, run_dir = command(a, job, str(k), str(a.eval_base + k), f"train-{k}")
    os.makedirs(os.path.dirname(run_dir), exist_ok=True)
    say(f"leaderboard: {job['rung']} {job['agent']} run {k}: {shown(cmd, a)}")
    t = time.monotonic()
    with open(f"{run_dir}.log", "w") as log:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=log, text=True)
    if p.returncode != 0:
        return f"leaderboard: {shlex.join(cmd)} exited {p.returncode}: see {run_dir}.log"
    stats = json.loads(p.stdout.strip().splitlines()[-1])
    train = stats.pop("train")
    result = {"task": job["rung"], "agent": job["agent"], "run": k, "train_seed": k, "eval_seed": a.eval_base + k,
              "commands": [shown(cmd, a)], "seconds": round(time.monotonic() - t, 3),
              "bound_fraction": stats["bound_fraction"], "failure_rate": 1 - stats["success_rate"],
              "evaluate": stats, "train": train}
    write_atomic(result_path(a, job, k), json.dumps(result, indent=1) + "\n")
    say(f"leaderboard: {job['rung']} {job['agent']} run {k}: bound fraction {result['bound_fraction']:.4f}, "
        f"failure rate {result['failure_rate']:.3f}, {result['seconds']:.0f} s")
    return None


def fly(a, jobs, write_atomic):
    """Makes every missing deep run's result, a.deep_parallel at a time, in order. After a failed
    run no other starts; those running finish and keep their results; then it exits naming the
    first failed run."""
    stop = threading.Event()

    def one(job_k):
        if stop.is_set():
            return None
        failed = fly_one(a, *job_k, write_atomic)
        if failed:
            stop.set()
        return failed

    with concurrent.futures.ThreadPoolExecutor(max_workers=a.deep_parallel) as pool:
        failed = [f for f in pool.map(one, pending(a, jobs)) if f]
    if failed:
        sys.exit(failed[0])


def markdown(a, jobs):
    """The board's paragraph on the deep rows, from their results."""
    runs = []
    for job in jobs:
        for k in range(a.deep_runs):
            with open(result_path(a, job, k)) as f:
                runs.append(json.load(f))
    secs = [r["train"]["seconds"] for r in runs]
    cpu = [r["train"]["cpu_seconds"] for r in runs]
    versions = ", ".join(f"{k} {v}" for k, v in runs[0]["train"]["versions"].items())
    algos = sorted({job["algo"] for job in jobs})
    continuous = [job["env"] for job in jobs if job["algo"] == "sac"]
    return [
        f"The deep-RL rows (`{leaderboard.deep_options_text(a)}`, "
        "`bench/leaderboard_deep.py`) are Stable-Baselines3's agents on every form of every rung "
        f"({', '.join(sorted({j['env'] for j in jobs}))}): PPO on each, SAC on the continuous ones "
        f"({', '.join(sorted(set(continuous))) if continuous else 'none registered'}). A deep agent's run k trains "
        "with `bench/deeprl.py --seed k` for "
        + " and ".join(f"{a.deep_timesteps[x]} environment steps ({x.upper()})" for x in algos) + " with SB3's default "
        "hyperparameters (`\"MlpPolicy\"`; "
        + "; ".join(f"{x.upper()} from {deeprl.ALGOS[x]['n_envs']} environment{'s' if deeprl.ALGOS[x]['n_envs'] != 1 else ''} "
                     "of SB3's `make_vec_env`" for x in algos)
        + "; observations and rewards normalized by SB3's `VecNormalize`, as `examples/python/sb3_ppo.py` does; "
        "torch on the CPU, one thread), then flies its deterministic policy on the C runs' episodes of the same k "
        f"(`evaluate --seed {a.eval_base} + k --episodes {a.eval_episodes}`). "
        f"Versions: {versions}. Training took {min(secs):.0f} to {max(secs):.0f} s of wall time per run "
        f"(mean {sum(secs) / len(secs):.0f} s; {min(cpu):.0f} to {max(cpu):.0f} s of CPU time) on this "
        f"{os.cpu_count()}-core machine while other jobs ran. "
        "A deep row's command runs from the repository root in the `--deep` environment (`bench/leaderboard.sh "
        "--deep` makes it: `out/leaderboard-deep-venv`); each run's model is `RESULTS/RUNG/AGENT/train-k/model.zip`, "
        "beside `vecnormalize.pkl` and SB3's `progress.csv`.",
        "",
    ]
