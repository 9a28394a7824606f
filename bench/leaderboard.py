"""The leaderboard: every agent on every rung of the task ladder, summarized with rliable.

Run through bench/leaderboard.sh, which provides rliable. For each rung (evaluate --list-tasks
--json: its config and its continuous form's) and each run k < --runs:
  - the C agents: train --config RUNG --agent A --episodes N --seed k, then evaluate its policy;
  - the baselines idle, random and pd: evaluate --baseline B --config RUNG;
  - on the rung's continuous form (a box action space), the rows random-continuous,
    pd-continuous and linear-continuous: the same commands with --config its continuous config
    (idle is left out: duty 0 steps as the idle action, bit for bit, so its row would be the
    discrete one's; the tabular agent learns only a discrete space);
each evaluation on --eval-episodes held-out episodes of evaluate --seed EVAL_BASE + k (evaluation
seeds have their top bit set, training seeds never: the two cannot overlap). Each run's result is
RESULTS/RUNG/AGENT/run-k.json (AGENT the row's name, e.g. pd-continuous), written atomically; a
run whose result exists is skipped, so an interrupted leaderboard continues where it stopped.
Then, per rung and agent, the interquartile mean (IQM) over the runs of the bound fraction and of
the failure rate (1 - success rate), with 95% stratified-bootstrap intervals (rliable), go into
the Markdown file and the figure (the rows on continuous forms dashed).

With --deep, also Stable-Baselines3's agents (bench/leaderboard_deep.py: PPO on every form of
every rung, SAC on the continuous ones), --deep-runs runs each of its algorithm's --deep-timesteps
environment steps, evaluated on the same episodes as the C runs of the same k; they need torch and
stable-baselines3 (bench/requirements-deeprl.txt), which bench/leaderboard.sh --deep installs.
"""

import argparse
import collections
import importlib.util
import json
import os
import shlex
import subprocess
import sys
import time
import warnings
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
C_AGENTS = ("linear", "tabular")
BASELINES = ("idle", "random", "pd")
# The baselines and C agents that also fly each rung's continuous form (see the docstring).
CONTINUOUS = ("random", "pd", "linear")
# A C row of the board: its name, the baseline or C agent it runs, and the key of the config it
# flies in an evaluate --list-tasks --json rung ("config", or "continuous": its continuous form).
CRow = collections.namedtuple("CRow", "name agent form")
C_ROWS = tuple(CRow(x, x, "config") for x in BASELINES + C_AGENTS) + tuple(
    CRow(f"{x}-continuous", x, "continuous") for x in CONTINUOUS)
# Run k evaluates on evaluate --seed EVAL_BASE + k.
EVAL_BASE = 1000
METRICS = (("bound_fraction", "bound fraction"), ("failure_rate", "failure rate"))
# What the deep rows import: rocketgym flies them, Stable-Baselines3 and torch learn them.
DEEP_NEEDS = ("rocketgym", "stable_baselines3", "torch")
# Environment steps of a deep run's training by default, per algorithm (bench/deeprl.py's ALGOS):
# SAC takes a gradient step per environment step, about 30x PPO's CPU time per step here.
DEEP_TIMESTEPS = {"ppo": 1000000, "sac": 100000}


def known_algo(algo):
    """algo, one of DEEP_TIMESTEPS's, or the options' error naming them."""
    if algo not in DEEP_TIMESTEPS:
        raise argparse.ArgumentTypeError(f"no algorithm '{algo}' (there are {', '.join(DEEP_TIMESTEPS)})")
    return algo


def budgets(text):
    """--deep-timesteps: N (every algorithm) or ALGO=N[,ALGO=N] (the others keep DEEP_TIMESTEPS')."""
    if "=" not in text:
        n = int(text)
        return {k: n for k in DEEP_TIMESTEPS}
    out = dict(DEEP_TIMESTEPS)
    for item in text.split(","):
        algo, _, n = item.partition("=")
        out[known_algo(algo)] = int(n)
    return out


def algos(text):
    """--deep-algos: ALGO[,ALGO] of DEEP_TIMESTEPS."""
    return [known_algo(algo) for algo in text.split(",")]


def deep_options_text(a):
    """The deep rows' options as the board's command gives them."""
    picked = "" if a.deep_algos == list(DEEP_TIMESTEPS) else f" --deep-algos {','.join(a.deep_algos)}"
    return f"--deep{picked} --deep-runs {a.deep_runs} --deep-timesteps {budgets_text(a.deep_timesteps)}"


def budgets_text(b):
    """--deep-timesteps as budgets() reads it back."""
    return ",".join(f"{k}={v}" for k, v in b.items())


def options(argv):
    ap = argparse.ArgumentParser(
        prog="bench/leaderboard.sh", description=__doc__.split("\n\n")[0],
        epilog="bench/leaderboard.sh also takes --python PY, first: an interpreter that has rliable (without it, "
               "the script makes a virtual environment, out/leaderboard-venv or $RG_LEADERBOARD_VENV, from "
               "bench/requirements-leaderboard.txt; with --deep, out/leaderboard-deep-venv or $RG_LEADERBOARD_DEEP_VENV, "
               "which adds bench/requirements-deeprl.txt and the rocketgym package built from the tree).")
    ap.add_argument("--bin", default=os.path.join(ROOT, "build", "bin"), help="the tools' directory (default build/bin)")
    ap.add_argument("--results", default=os.path.join(ROOT, "out", "leaderboard"),
                    help="per-run results; kept between runs (default out/leaderboard)")
    ap.add_argument("--doc", default=os.path.join(ROOT, "docs", "leaderboard.md"), help="the Markdown written (default docs/leaderboard.md)")
    ap.add_argument("--figure", default=os.path.join(ROOT, "docs", "figures", "leaderboard.png"),
                    help="the PNG written, linked from --doc (default docs/figures/leaderboard.png)")
    ap.add_argument("--tasks", default="all", help="rungs, as evaluate --tasks takes them (default all), shown and checked in the ladder's order")
    ap.add_argument("--episodes", type=int, help="train --episodes of the C agents (default 50000)")
    ap.add_argument("--runs", type=int,
                    help="training seeds of each C agent, and evaluation seeds of each agent (default 5)")
    ap.add_argument("--eval-episodes", type=int, help="evaluate --episodes (default 1000)")
    ap.add_argument("--reps", type=int, help="bootstrap replications (default 10000)")
    ap.add_argument("--threads", type=int, default=1, help="train/evaluate --threads; results do not depend on it")
    ap.add_argument("--quick", action="store_true",
                    help="a short check: the defaults become --episodes 2000 --runs 3 --eval-episodes 100 --reps 1000 "
                         "(and --deep-runs 2 --deep-timesteps 2048)")
    ap.add_argument("--deep", action="store_true",
                    help="also the deep-RL rows (Stable-Baselines3 PPO, and SAC on continuous forms): hours, not minutes")
    ap.add_argument("--deep-algos", type=algos, default=list(DEEP_TIMESTEPS), metavar="ALGO,...",
                    help=f"the deep algorithms to run and show (default {','.join(DEEP_TIMESTEPS)}): "
                         "a board in pieces, e.g. PPO on every rung before SAC")
    ap.add_argument("--deep-runs", type=int, help="training seeds of each deep agent (default 3)")
    ap.add_argument("--deep-parallel", type=int, default=1, metavar="N",
                    help="deep runs at a time (default 1; each takes one core); results do not depend on it")
    ap.add_argument("--deep-timesteps", type=budgets, metavar="N|ALGO=N,...",
                    help="environment steps of each deep run's training, for every algorithm or per algorithm "
                         f"(default {budgets_text(DEEP_TIMESTEPS)})")
    a = ap.parse_args(argv)
    for name, full, quick in (("episodes", 50000, 2000), ("runs", 5, 3), ("eval_episodes", 1000, 100),
                              ("reps", 10000, 1000), ("deep_runs", 3, 2), ("deep_timesteps", DEEP_TIMESTEPS, budgets("2048"))):
        if getattr(a, name) is None:
            setattr(a, name, quick if a.quick else full)
    for name in ("episodes", "runs", "eval_episodes", "reps", "threads", "deep_parallel"):
        if getattr(a, name) < 1:
            ap.error(f"--{name.replace('_', '-')} must be at least 1")
    if min(a.deep_timesteps.values()) < 1:
        ap.error("--deep-timesteps must be at least 1 for every algorithm")
    for name in ("runs", "deep_runs"):
        if getattr(a, name) < 2:
            ap.error(f"--{name.replace('_', '-')} must be at least 2 for an interval")
    if a.deep_runs > a.runs:  # run k evaluates on the episodes of the C runs' run k
        ap.error("--deep-runs must be at most --runs")
    a.eval_base = EVAL_BASE
    return a


def tool(a, name):
    return os.path.join(a.bin, name)


def run_json(cmd):
    """Runs cmd and returns its stdout parsed as JSON; exits naming the command on failure."""
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        sys.exit(f"leaderboard: {shlex.join(cmd)} exited {p.returncode}: {p.stderr.strip()}")
    return json.loads(p.stdout)


def write_atomic(path, text):
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "w") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def shown(cmd, a):
    """A command as the leaderboard prints it: the tools by name, paths relative to the results,
    and the shell loop's seed expressions ($s) left for the shell."""
    out = []
    for w in cmd:
        if w.startswith(a.bin + os.sep):
            w = os.path.basename(w)
        elif w.startswith(a.results + os.sep):
            w = os.path.relpath(w, a.results)
        out.append(w if "$" in w else shlex.quote(w))
    return " ".join(out)


def commands(a, rung, row, train_seed, eval_seed, run_name):
    """The commands of a run of row (a CRow) on rung (a baseline: evaluate; a C agent: train into
    RESULTS/RUNG/ROW/run_name, then evaluate its policy), and that training directory."""
    ev = ["--episodes", str(a.eval_episodes), "--seed", eval_seed, "--threads", str(a.threads), "--json"]
    config = rung[row.form]
    if row.agent in BASELINES:
        return [[tool(a, "evaluate"), "--baseline", row.agent, "--config", config] + ev], None
    run_dir = os.path.join(a.results, rung["name"], row.name, run_name)
    train = [tool(a, "train"), "--config", config, "--agent", row.agent, "--episodes", str(a.episodes),
             "--seed", train_seed, "--threads", str(a.threads), "--out", run_dir, "--overwrite", "--quiet"]
    return [train, [tool(a, "evaluate"), "--policy", os.path.join(run_dir, "policy.json")] + ev], run_dir


def run_commands(a, rung, row, k):
    """The commands of run k."""
    return commands(a, rung, row, str(k), str(EVAL_BASE + k), f"train-{k}")


def flies(row, rung):
    """Whether row has a run on rung: the rung has the form it flies (a continuous form, or none)."""
    return rung.get(row.form) is not None


def run_ok(cmd):
    p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        sys.exit(f"leaderboard: {shlex.join(cmd)} exited {p.returncode}: {p.stderr.strip()}")


def pin(path, mine, advice):
    """The runs beside path (a JSON file of their settings) are of mine: path is written if it is
    missing; other settings, or a file that is not JSON, stop the leaderboard with advice."""
    if not os.path.exists(path):
        write_atomic(path, json.dumps(mine) + "\n")
        return
    try:
        with open(path, encoding="utf-8") as f:
            theirs = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"leaderboard: {path}: not a settings file ({e}): move it aside, or give another --results")
    if theirs != mine:
        sys.exit(f"leaderboard: {os.path.dirname(path)} holds runs of {theirs}, not {mine}: {advice}")


def check_settings(a):
    """The results directory holds C runs of one set of budgets (RESULTS/settings.json): another
    set is refused, not mixed. (Each deep agent keeps its own: leaderboard_deep.check.)"""
    os.makedirs(a.results, exist_ok=True)
    pin(os.path.join(a.results, "settings.json"), {"episodes": a.episodes, "eval_episodes": a.eval_episodes,
                                                   "eval_base": EVAL_BASE}, "give another --results")


def fly(a, rungs):
    """Makes every missing run result."""
    check_settings(a)
    for rung in rungs:
        for row in C_ROWS:
            if not flies(row, rung):
                continue
            agent = row.name
            os.makedirs(os.path.join(a.results, rung["name"], agent), exist_ok=True)
            for k in range(a.runs):
                out = os.path.join(a.results, rung["name"], agent, f"run-{k}.json")
                if os.path.exists(out):
                    continue
                cmds, run_dir = run_commands(a, rung, row, k)
                t = time.monotonic()
                for c in cmds[:-1]:
                    run_ok(c)
                stats = run_json(cmds[-1])
                result = {"task": rung["name"], "agent": agent, "run": k,
                          "train_seed": k if run_dir else None, "eval_seed": EVAL_BASE + k,
                          "commands": [shown(c, a) for c in cmds], "seconds": round(time.monotonic() - t, 3),
                          "bound_fraction": stats["bound_fraction"], "failure_rate": 1 - stats["success_rate"],
                          "evaluate": stats}
                write_atomic(out, json.dumps(result, indent=1) + "\n")
                print(f"leaderboard: {rung['name']} {agent} run {k}: bound fraction "
                      f"{result['bound_fraction']:.4f}, failure rate {result['failure_rate']:.3f}", file=sys.stderr)


def load_runs(a, task, agent, n):
    runs = []
    for k in range(n):
        with open(os.path.join(a.results, task, agent, f"run-{k}.json")) as f:
            runs.append(json.load(f))
    return runs


def board(a, rungs):
    """The agents of the board, in order: [{"agent", "runs", "continuous", "on": {rung name: the
    shell loop of its runs there}}]: the C rows (C_ROWS) on every rung that has their form, then
    the deep agents (--deep); "continuous" is whether the row flies the rungs' continuous forms."""
    out = []
    for row in C_ROWS:
        on = {r["name"]: loop_command(a, r, row) for r in rungs if flies(row, r)}
        if on:
            out.append({"agent": row.name, "runs": a.runs, "continuous": row.form == "continuous", "on": on})
    deep, continuous = {}, {}
    if a.deep_jobs:
        import leaderboard_deep
    by_name = {r["name"]: r for r in rungs}
    for job in a.deep_jobs:
        deep.setdefault(job["agent"], {})[job["rung"]] = leaderboard_deep.loop_command(a, job)
        continuous[job["agent"]] = job["env"] == by_name[job["rung"]].get("continuous_id")
    return out + [{"agent": agent, "runs": a.deep_runs, "continuous": continuous[agent], "on": on}
                  for agent, on in deep.items()]


def summarize(a, agents):
    """{rung: {agent: {metric: (iqm, lo, hi), "seconds": of its runs}}} with rliable's stratified
    bootstrap."""
    import numpy as np
    from rliable import library as rly
    from scipy import stats

    # One (runs, rungs x metrics) matrix per agent: the stratified bootstrap resamples the runs of
    # each column on its own, so column c's interval is that of its rung and metric alone.
    cols = {row["agent"]: [(t, key) for t in row["on"] for key, _ in METRICS] for row in agents}
    runs = {row["agent"]: {t: load_runs(a, t, row["agent"], row["runs"]) for t in row["on"]} for row in agents}
    scores = {row["agent"]: np.array([[runs[row["agent"]][t][k][key] for t, key in cols[row["agent"]]]
                                      for k in range(row["runs"])]) for row in agents}
    # rliable's StratifiedBootstrap draws its resamples from numpy's global generator, whatever
    # its random_state: seeded here, or the intervals would differ from one summary to the next,
    # and seeded per row (by the CRC-32 of its name), so that a row's interval depends on its runs
    # alone, not on which other rows the board has (a board of the C rows alone, as a clean clone
    # makes in minutes, gives them the intervals of the board with the deep rows).
    point, interval = {}, {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FutureWarning)  # arch on rliable's random_state
        for agent, x in scores.items():
            np.random.seed(zlib.crc32(agent.encode()))
            # rliable's aggregate_iqm (scipy's 25% trimmed mean) of each column, all in one call.
            p, i = rly.get_interval_estimates({agent: x}, lambda y: stats.trim_mean(y, 0.25, axis=0), reps=a.reps,
                                              random_state=np.random.RandomState(0))
            point[agent], interval[agent] = p[agent], i[agent]
    table = {}
    for agent, by in runs.items():
        for t, rs in by.items():
            table.setdefault(t, {})[agent] = {"seconds": sum(r["seconds"] for r in rs),
                                              "ceiling": sum(r["evaluate"]["mean_ceiling"] for r in rs) /
                                              sum(r["evaluate"]["mean_bound"] for r in rs)}
        for c, (t, key) in enumerate(cols[agent]):
            table[t][agent][key] = (float(point[agent][c]), float(interval[agent][0][c]), float(interval[agent][1][c]))
    return table


def loop_command(a, rung, row):
    """The shell loop that reproduces a C row's runs (tools on PATH, run directories in the cwd)."""
    cmds, _ = commands(a, rung, row, "$s", f"$(({EVAL_BASE} + s))", "train-$s")
    return f"for s in $(seq 0 {a.runs - 1}); do " + " && ".join(shown(c, a) for c in cmds) + "; done"


def figure(a, rungs, agents, table):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8.0, 4.0), dpi=100)
    x = {r["name"]: i for i, r in enumerate(rungs)}
    # One colour per agent, its two forms alike (solid discrete, dashed continuous): more rows than
    # the colour cycle has would otherwise repeat colours across agents.
    kinds = list(dict.fromkeys(row["agent"].removesuffix("-continuous") for row in agents))
    colours = plt.get_cmap("tab10" if len(kinds) <= 10 else "tab20")
    for i, row in enumerate(agents):
        dx = (i - (len(agents) - 1) / 2) * 0.06
        p = [table[t][row["agent"]]["bound_fraction"] for t in row["on"]]
        ax.errorbar([x[t] + dx for t in row["on"]], [v[0] for v in p],
                    yerr=[[v[0] - v[1] for v in p], [v[2] - v[0] for v in p]], marker="o", capsize=3,
                    color=colours(kinds.index(row["agent"].removesuffix("-continuous"))),
                    linestyle="--" if row["continuous"] else "-", label=row["agent"])
    ax.set_xticks(list(x.values()), list(x), fontsize="small")  # the rungs' names side by side, not overlapping
    ax.set_xlabel("rung of the task ladder")
    ax.set_ylabel("bound fraction (IQM, 95% CI)")
    ax.set_ylim(-0.05, 1.1)
    ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize="small")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(a.figure)), exist_ok=True)
    tmp = f"{a.figure}.tmp{os.getpid()}.png"
    fig.savefig(tmp, metadata={"Software": None})
    os.replace(tmp, a.figure)


def deep_markdown(a):
    import leaderboard_deep

    return leaderboard_deep.markdown(a, a.deep_jobs)


def order_breaks(rungs, agents, table):
    """Where an agent scores better on a rung than on the one below it (the rungs easiest first):
    its IQM bound fraction there above the upper end of its interval on the lower rung. Returns
    [(agent, lower rung, higher rung, lower (iqm, lo, hi), higher (iqm, lo, hi))]."""
    out = []
    names = [r["name"] for r in rungs]
    for row in agents:
        on = [t for t in names if t in row["on"]]
        for lower, higher in zip(on, on[1:]):
            lo, hi = table[lower][row["agent"]]["bound_fraction"], table[higher][row["agent"]]["bound_fraction"]
            if hi[0] > lo[2]:
                out.append((row["agent"], lower, higher, lo, hi))
    return out


def order_markdown(rungs, agents, table):
    """The board's paragraph on the ladder's order (order_breaks)."""
    breaks = order_breaks(rungs, agents, table)
    head = ("Up the ladder: an agent scores better on a rung than on the one below when its IQM bound fraction "
            "there is above its interval's upper end on the lower rung. ")
    if not breaks:
        return [head + "No agent does.", ""]
    return [head + "These do: " + "; ".join(
        f"`{agent}` on {higher} ({h[0]:.4f}) over {lower} ({l[0]:.4f} [{l[1]:.4f}, {l[2]:.4f}])"
        for agent, lower, higher, l, h in breaks) + ".", ""]


def markdown(a, rungs, agents, table):
    from importlib.metadata import version

    def cell(v):
        return f"{v[0]:.4f} [{v[1]:.4f}, {v[2]:.4f}]"

    def names(xs):
        xs = [f"`{x}`" for x in xs]
        return " and ".join(filter(None, [", ".join(xs[:-1]), xs[-1]]))

    out = [
        "# Leaderboard",
        "",
        "Every agent on every rung of the [task ladder](agents.md#the-task-ladder), made by",
        f"`bench/leaderboard.sh --tasks {a.tasks} --episodes {a.episodes} --runs {a.runs} --eval-episodes "
        f"{a.eval_episodes} --reps {a.reps}"
        f"{f' {deep_options_text(a)}' if a.deep else ''}` "
        f"(`bench/leaderboard.py`, whose defaults these are{' with --quick' if a.quick else ''}). Each "
        f"baseline and C agent has {a.runs} runs: a C agent's run k trains with `train --seed k` "
        f"({a.episodes} episodes, every kind counted: `train --help`) and evaluates its policy; a "
        "baseline's run k evaluates the baseline. Run k evaluates on "
        f"{a.eval_episodes} held-out episodes of `evaluate --seed {EVAL_BASE} + k`: evaluation seeds have their top "
        "bit set and training seeds never, so no evaluation episode was trained on.",
        "",
        "Each cell is the interquartile mean (IQM) over the runs with its 95% stratified-bootstrap "
        f"interval ({a.reps} replications, rliable {version('rliable')}, numpy's global generator seeded per row by the CRC-32 of its name, so a row's interval depends on its runs alone): the bound "
        "fraction (mean return / mean bound; slightly above 1 is possible, never above the ceiling, "
        "given under each rung's title) and the failure rate (1 - success rate: episodes ended by a tilt or a fall). "
        "The command of each row runs its runs with the tools on PATH.",
        "",
        f"The rows {names(r.name for r in C_ROWS if r.form == 'continuous')} (dashed in the figure) fly "
        "each rung's continuous form (`evaluate --list-tasks`: the same rocket, task and episodes with a box "
        "action space, a duty cycle per thruster and, where the rung has one, the throttle's command): the same "
        f"commands as {names(CONTINUOUS)} with `--config` that form's config. `idle` would score there "
        "exactly as on the discrete form (duty 0 steps as the idle action, bit for bit), and the tabular "
        "agent learns only a discrete space.",
        "",
        f"The runs took {sum(row['seconds'] for t in table.values() for row in t.values()):.0f} s on "
        f"{os.cpu_count()} cores (`--threads {a.threads}`; the column `s` gives each row's); each run's result is "
        "`RESULTS/RUNG/AGENT/run-k.json` (`--results`).",
        "",
    ] + (deep_markdown(a) if a.deep else [
        "The deep-RL rows (Stable-Baselines3 PPO, and SAC on continuous forms) are made by `--deep` "
        "(`bench/leaderboard_deep.py`), given time: they are not on this board.", ""]) + [
        f"![each agent's bound fraction across the rungs]({os.path.relpath(a.figure, os.path.dirname(os.path.abspath(a.doc)))})",
        "",
    ] + order_markdown(rungs, agents, table)
    for rung in rungs:
        out += [f"## {rung['name']}", "",
                f"`{rung['config']}`, Gymnasium `{rung['id']}`: {rung['summary']}. "
                + (f"Its continuous form: `{rung['continuous']}`, Gymnasium `{rung['continuous_id']}`. "
                   if rung.get("continuous") is not None else "")
                + "The ceiling is "
                f"{table[rung['name']]['pd']['ceiling']:.4f} of the bound on these episodes.", "",
                "| agent | runs | bound fraction | failure rate | s | command |", "| --- | --- | --- | --- | --- | --- |"]
        for row in agents:
            if rung["name"] in row["on"]:
                r = table[rung["name"]][row["agent"]]
                out.append(f"| {row['agent']} | {row['runs']} | {cell(r['bound_fraction'])} | {cell(r['failure_rate'])} "
                           f"| {r['seconds']:.1f} | `{row['on'][rung['name']]}` |")
        out.append("")
    os.makedirs(os.path.dirname(os.path.abspath(a.doc)), exist_ok=True)
    write_atomic(a.doc, "\n".join(out))


def deep_jobs(a, rungs, every):
    """The deep runs' agents (leaderboard_deep.plan), once this interpreter is known to run them."""
    gone = [m for m in DEEP_NEEDS if importlib.util.find_spec(m) is None]
    if gone:
        sys.exit(f"leaderboard: --deep needs {', '.join(DEEP_NEEDS)} (bench/requirements-deeprl.txt and the package), "
                 f"and {sys.executable} has no {', no '.join(gone)}: run bench/leaderboard.sh --deep without --python "
                 "(it installs them), or give a --python that has them")
    import gymnasium
    import leaderboard_deep

    import rocketgym

    theirs = [(t.name, t.config, t.id) for t in rocketgym.tasks()] + [
        (t.config, t.id) for t in rocketgym.tasks(continuous=True)]
    mine = [(r["name"], r["config"], r["id"]) for r in every] + [
        (r["continuous"], r["continuous_id"]) for r in every if r.get("continuous") is not None]
    if theirs != mine:
        sys.exit(f"leaderboard: the rocketgym package ({rocketgym.__file__}) lists other rungs than "
                 f"{tool(a, 'evaluate')} --list-tasks: install the package of the tools' tree")
    return [j for j in leaderboard_deep.plan(rungs, every, gymnasium.registry) if j["algo"] in a.deep_algos]


def chosen(every, tasks):
    """The rungs --tasks names (every: the ladder's, easiest first, by name), in the ladder's order
    whatever the order named (the board checks each rung against the one below it), each once."""
    names = list(every) if tasks == "all" else tasks.split(",")
    for n in names:
        if n not in every:
            sys.exit(f"leaderboard: --tasks: no task '{n}' (evaluate --list-tasks lists them)")
    return [r for n, r in every.items() if n in names]


def main(argv):
    a = options(argv)
    a.bin, a.results = os.path.abspath(a.bin), os.path.abspath(a.results)
    for t in ("train", "evaluate"):
        if not os.access(tool(a, t), os.X_OK):
            sys.exit(f"leaderboard: no {tool(a, t)}: build the tools, or give --bin")
    every = {r["name"]: r for r in run_json([tool(a, "evaluate"), "--list-tasks", "--json"])}
    rungs = chosen(every, a.tasks)
    a.deep_jobs = deep_jobs(a, rungs, list(every.values())) if a.deep else []
    t0 = time.monotonic()
    fly(a, rungs)
    if a.deep:
        import leaderboard_deep

        leaderboard_deep.check(a, a.deep_jobs)
        leaderboard_deep.fly(a, a.deep_jobs, write_atomic)
    agents = board(a, rungs)
    table = summarize(a, agents)
    figure(a, rungs, agents, table)
    markdown(a, rungs, agents, table)
    print(f"leaderboard: wrote {a.doc} and {a.figure} in {time.monotonic() - t0:.0f} s", file=sys.stderr)


if __name__ == "__main__":
    main(sys.argv[1:])
