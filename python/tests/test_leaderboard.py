"""bench/leaderboard.sh --quick: the leaderboard script runs, resumes, and writes every rung's table,
with the C rows on each rung's continuous form."""

import importlib.util
import json
import os
import subprocess
import sys

import pytest

import rocketgym
from rg_testutil import ROOT

needs_tools = pytest.mark.skipif(not os.environ.get("ROCKETGYM_BIN_DIR"), reason="needs the tools (ROCKETGYM_BIN_DIR)")


def leaderboard(tmp_path, *more):
    cmd = [os.path.join(ROOT, "bench", "leaderboard.sh"), "--python", sys.executable, "--bin",
           os.environ["ROCKETGYM_BIN_DIR"], "--quick", "--results", str(tmp_path / "results"), "--doc",
           str(tmp_path / "leaderboard.md"), "--figure", str(tmp_path / "figures" / "leaderboard.png"), *more]
    # The wheel's test run puts only the venv on PATH; the script is a shell script over coreutils.
    env = dict(os.environ, PATH=os.environ.get("PATH", "") + os.pathsep + "/usr/bin:/bin")
    return subprocess.run(cmd, capture_output=True, text=True, env=env)


@needs_tools
def test_leaderboard_quick_writes_a_table_per_rung_and_resumes(tmp_path):
    r = leaderboard(tmp_path)
    assert r.returncode == 0, r.stderr
    doc = (tmp_path / "leaderboard.md").read_text()
    assert (tmp_path / "figures" / "leaderboard.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "](figures/leaderboard.png)" in doc
    for task, form in zip(rocketgym.tasks(), rocketgym.tasks(continuous=True)):
        table = doc.split(f"## {task.name}\n")[1].split("\n## ")[0]
        for agent in ("idle", "random", "pd", "linear", "tabular", "random-continuous", "pd-continuous",
                      "linear-continuous"):
            assert f"\n| {agent} | 3 | " in table, agent
        assert "\n| idle-continuous |" not in table and "\n| tabular-continuous |" not in table
        assert f"train --config {task.config} --agent linear --episodes 2000 --seed $s" in table
        assert f"train --config {form.config} --agent linear --episodes 2000 --seed $s --threads 1 --out " \
               f"{task.name}/linear-continuous/train-$s " in table
        assert f"evaluate --baseline pd --config {form.config} --episodes 100" in table
        assert f"`{form.config}`, Gymnasium `{form.id}`" in table
        for agent in ("linear", "linear-continuous"):
            run = json.loads((tmp_path / "results" / task.name / agent / "run-2.json").read_text())
            assert run["train_seed"] == 2 and run["eval_seed"] == 1002
            assert run["failure_rate"] == 1 - run["evaluate"]["success_rate"]
    # A continuous row's run is its command's: the PD law on the continuous config.
    run = json.loads((tmp_path / "results" / "takeoff-gusts" / "pd-continuous" / "run-1.json").read_text())
    out = subprocess.run([os.path.join(os.environ["ROCKETGYM_BIN_DIR"], "evaluate"), "--baseline", "pd", "--config",
                          "builtin:takeoff-gusts-continuous", "--episodes", "100", "--seed", "1001", "--json"],
                         check=True, capture_output=True, text=True).stdout
    assert run["evaluate"] == json.loads(out)
    # A second run makes no run again; a removed result is made again, the same.
    path = tmp_path / "results" / "takeoff" / "tabular" / "run-1.json"
    before = json.loads(path.read_text())
    path.unlink()
    r = leaderboard(tmp_path)
    assert r.returncode == 0, r.stderr
    assert r.stderr.count(" run ") == 1 and "takeoff tabular run 1:" in r.stderr
    after = json.loads(path.read_text())
    assert after["evaluate"] == before["evaluate"]


@needs_tools
def test_leaderboard_refuses_results_of_other_budgets(tmp_path):
    more = ("--tasks", "takeoff", "--runs", "2", "--eval-episodes", "20")
    assert leaderboard(tmp_path, *more, "--episodes", "1500").returncode == 0
    r = leaderboard(tmp_path, *more)
    assert r.returncode != 0 and "give another --results" in r.stderr
    r = leaderboard(tmp_path, *more, "--deep-runs", "3")
    assert r.returncode == 2 and "--deep-runs must be at most --runs" in r.stderr


@needs_tools
@pytest.mark.skipif(importlib.util.find_spec("torch") is not None, reason="checks the refusal without torch")
def test_leaderboard_deep_without_torch_refuses_before_any_run_naming_what_it_needs(tmp_path):
    r = leaderboard(tmp_path, "--deep")
    assert r.returncode == 1
    assert "--deep needs rocketgym, stable_baselines3, torch (bench/requirements-deeprl.txt" in r.stderr
    assert f"{sys.executable} has no stable_baselines3, no torch" in r.stderr
    assert not (tmp_path / "results").exists()


def test_leaderboard_summary_of_the_same_runs_gives_the_same_intervals(tmp_path):
    sys.path.insert(0, os.path.join(ROOT, "bench"))
    import leaderboard

    a = leaderboard.options(["--results", str(tmp_path), "--runs", "4", "--reps", "200"])
    a.results, a.deep_jobs = str(tmp_path), []
    rungs = [{"name": "takeoff"}, {"name": "takeoff-hard"}]
    for r, rung in enumerate(rungs):
        for i, agent in enumerate(leaderboard.BASELINES + leaderboard.C_AGENTS):
            (tmp_path / rung["name"] / agent).mkdir(parents=True)
            for k in range(4):
                x = 0.5 + 0.1 * i - 0.05 * r + 0.01 * k * k
                run = {"seconds": 1.0, "bound_fraction": x, "failure_rate": 1 - x,
                       "evaluate": {"mean_ceiling": 101.0, "mean_bound": 100.0}}
                (tmp_path / rung["name"] / agent / f"run-{k}.json").write_text(json.dumps(run))
    agents = [{"agent": row["agent"], "runs": row["runs"], "on": dict.fromkeys(row["on"])}
              for row in leaderboard.board(a, [dict(r, config="", id="", summary="") for r in rungs])]
    first = leaderboard.summarize(a, agents)
    assert leaderboard.summarize(a, agents) == first
    lo, hi = first["takeoff"]["pd"]["bound_fraction"][1:]
    assert lo < hi


def test_leaderboard_rows_on_continuous_forms_are_only_where_a_rung_has_one_and_move_no_other_interval(tmp_path):
    sys.path.insert(0, os.path.join(ROOT, "bench"))
    import leaderboard

    a = leaderboard.options(["--results", str(tmp_path), "--runs", "4", "--reps", "200"])
    a.results, a.deep_jobs = str(tmp_path), []
    rungs = [{"name": "takeoff", "config": "builtin:takeoff", "id": "", "summary": "",
              "continuous": "builtin:takeoff-continuous", "continuous_id": ""},
             {"name": "takeoff-hard", "config": "builtin:takeoff-hard", "id": "", "summary": "", "continuous": None,
              "continuous_id": None}]
    rows = leaderboard.board(a, rungs)
    names = [row["agent"] for row in rows]
    assert names == ["idle", "random", "pd", "linear", "tabular", "random-continuous", "pd-continuous",
                     "linear-continuous"]
    for row in rows:
        assert list(row["on"]) == (["takeoff"] if row["continuous"] else ["takeoff", "takeoff-hard"]), row["agent"]
    assert "--agent linear --episodes 50000 --seed $s --threads 1 --out takeoff/linear-continuous/train-$s" in \
        rows[names.index("linear-continuous")]["on"]["takeoff"]
    assert "--config builtin:takeoff-continuous" in rows[names.index("pd-continuous")]["on"]["takeoff"]
    # A deep row after them (as --deep adds): its interval is the one of a board without them.
    rows.append({"agent": "ppo", "runs": 4, "continuous": False, "on": dict.fromkeys(["takeoff", "takeoff-hard"])})
    for i, row in enumerate(rows):
        for rung in row["on"]:
            (tmp_path / rung / row["agent"]).mkdir(parents=True)
            for k in range(4):
                x = 0.3 + 0.05 * i + 0.02 * k * k
                run = {"seconds": 1.0, "bound_fraction": x, "failure_rate": 1 - x,
                       "evaluate": {"mean_ceiling": 101.0, "mean_bound": 100.0}}
                (tmp_path / rung / row["agent"] / f"run-{k}.json").write_text(json.dumps(run))
    every = leaderboard.summarize(a, rows)
    assert every["takeoff"]["linear-continuous"]["bound_fraction"][1] < every["takeoff"]["linear-continuous"][
        "bound_fraction"][2]
    without = leaderboard.summarize(a, [row for row in rows if not row["continuous"]])
    for rung, by in without.items():
        for agent, cell in by.items():
            assert every[rung][agent] == cell, (rung, agent)
    # And the C rows' intervals are those of a board without the deep row (a clean clone's C rows).
    c_only = leaderboard.summarize(a, rows[:-1])
    for rung, by in c_only.items():
        for agent, cell in by.items():
            assert every[rung][agent] == cell, (rung, agent)


def test_leaderboard_order_breaks_name_an_agent_above_its_interval_on_the_rung_below():
    sys.path.insert(0, os.path.join(ROOT, "bench"))
    import leaderboard

    rungs = [{"name": n} for n in ("takeoff", "takeoff-hard", "takeoff-air")]
    agents = [{"agent": "pd", "on": dict.fromkeys(["takeoff", "takeoff-hard", "takeoff-air"])},
              {"agent": "sac", "on": dict.fromkeys(["takeoff", "takeoff-air"])}]
    bf = {("takeoff", "pd"): (0.99, 0.98, 0.995), ("takeoff-hard", "pd"): (0.994, 0.99, 0.996),
          ("takeoff-air", "pd"): (0.9, 0.8, 0.95), ("takeoff", "sac"): (0.4, 0.3, 0.5),
          ("takeoff-air", "sac"): (0.51, 0.45, 0.6)}
    table = {}
    for (t, agent), v in bf.items():
        table.setdefault(t, {})[agent] = {"bound_fraction": v}
    # pd's 0.994 on takeoff-hard is within takeoff's interval; sac's 0.51 on takeoff-air (the rung
    # above takeoff among its rungs) is above it.
    assert leaderboard.order_breaks(rungs, agents, table) == [("sac", "takeoff", "takeoff-air", (0.4, 0.3, 0.5),
                                                               (0.51, 0.45, 0.6))]
    text = leaderboard.order_markdown(rungs, agents, table)[0]
    assert "`sac` on takeoff-air (0.5100) over takeoff (0.4000 [0.3000, 0.5000])" in text
    table["takeoff-air"]["sac"]["bound_fraction"] = (0.5, 0.45, 0.6)
    assert leaderboard.order_breaks(rungs, agents, table) == []
    assert leaderboard.order_markdown(rungs, agents, table)[0].endswith("No agent does.")


def test_leaderboard_tasks_are_taken_in_the_ladders_order_each_once_and_an_unknown_one_is_refused():
    sys.path.insert(0, os.path.join(ROOT, "bench"))
    import leaderboard

    every = {t.name: {"name": t.name} for t in rocketgym.tasks()}
    ladder = [t.name for t in rocketgym.tasks()]
    assert [r["name"] for r in leaderboard.chosen(every, "all")] == ladder
    # Named from the top down and twice, they still go easiest first: the order check compares
    # each rung with the one below it.
    named = ",".join([ladder[-1], ladder[0], ladder[-1]])
    assert [r["name"] for r in leaderboard.chosen(every, named)] == [ladder[0], ladder[-1]]
    with pytest.raises(SystemExit, match="--tasks: no task 'takeoff-moon'"):
        leaderboard.chosen(every, "takeoff,takeoff-moon")
