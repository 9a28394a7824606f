"""The task ladder: rocketgym.tasks() is the library's table, and each rung's id makes its task."""

import json
import os
import subprocess

import gymnasium
import pytest
from gymnasium.utils.env_checker import check_env

import rocketgym
from rg_testutil import ROOT


def test_tasks_are_distinct_rungs_the_default_task_first():
    tasks = rocketgym.tasks()
    assert len(tasks) >= 2
    assert tasks[0].id == rocketgym.ENV_ID and tasks[0].config == "builtin:takeoff"
    assert len({t.name for t in tasks}) == len({t.id for t in tasks}) == len(tasks)
    for t in tasks:
        assert t.config == f"builtin:{t.name}" and t.summary


@pytest.mark.parametrize("task", rocketgym.tasks() + rocketgym.tasks(continuous=True), ids=lambda t: t.id)
def test_every_task_id_makes_its_config_and_passes_check_env(task):
    env = gymnasium.make(task.id)
    assert env.unwrapped.model.label == task.config
    assert env.spec.max_episode_steps is None  # the config truncates at its own horizon
    check_env(env.unwrapped, skip_render_check=True)
    obs, info = env.reset(seed=1)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    assert env.observation_space.contains(obs)
    env.close()
    envs = gymnasium.make_vec(task.id, num_envs=3)
    assert envs.unwrapped.model.label == task.config
    envs.reset(seed=2)
    envs.step(envs.action_space.sample())
    envs.close()


def test_continuous_tasks_are_the_core_ladders_continuous_forms():
    rows = rocketgym._core.ladder()
    forms = rocketgym.tasks(continuous=True)
    assert [(t.config, t.id) for t in forms] == [(r[4], r[5]) for r in rows if r[4] is not None]
    assert len(forms) == len(rows)  # every rung has a continuous form today
    for t, rung in zip(forms, rocketgym.tasks()):
        assert t.name == t.config.removeprefix("builtin:") == rung.name + "-continuous"
        assert t.summary == rung.summary
    assert len({t.id for t in forms + rocketgym.tasks()}) == 2 * len(rows)


@pytest.mark.skipif(not os.environ.get("ROCKETGYM_BIN_DIR"), reason="needs the tools (ROCKETGYM_BIN_DIR)")
def test_tasks_are_those_evaluate_lists():
    out = subprocess.run([os.path.join(os.environ["ROCKETGYM_BIN_DIR"], "evaluate"), "--list-tasks", "--json"],
                         check=True, capture_output=True, text=True).stdout
    rungs = json.loads(out)
    assert [rocketgym.Task(t["name"], t["config"], t["id"], t["summary"]) for t in rungs] == rocketgym.tasks()
    assert [(t["continuous"], t["continuous_id"]) for t in rungs if t["continuous"]] == [
        (t.config, t.id) for t in rocketgym.tasks(continuous=True)]


def test_the_agents_docs_ladder_table_is_the_librarys():
    with open(os.path.join(ROOT, "docs", "agents.md")) as f:
        doc = f.read().split("### The task ladder\n")[1].split("\n#")[0]
    rows = [line.split(" | ") for line in doc.splitlines() if line.startswith("| `")]
    want = [[t.name, t.config, t.id, form.config, form.id]
            for t, form in zip(rocketgym.tasks(), rocketgym.tasks(continuous=True))]
    assert [[c.strip("|` ") for c in row] for row in rows] == want


@pytest.mark.skipif(not os.environ.get("ROCKETGYM_BIN_DIR"), reason="needs the tools (ROCKETGYM_BIN_DIR)")
@pytest.mark.parametrize("which", ["all", "continuous"])
def test_evaluate_on_every_task_equals_the_evaluate_tools_tasks(which):
    out = subprocess.run([os.path.join(os.environ["ROCKETGYM_BIN_DIR"], "evaluate"), "--baseline", "pd", "--tasks",
                          which, "--episodes", "50", "--seed", "7", "--json"],
                         check=True, capture_output=True, text=True).stdout
    tool = json.loads(out)
    mine = {t.name: rocketgym.evaluate(rocketgym.baseline_policy("pd", t.config), episodes=50, seed=7)
            for t in rocketgym.tasks(continuous=which == "continuous")}
    assert list(mine) == list(tool)
    for name, r in mine.items():
        assert r == pytest.approx(tool[name], rel=1e-15), name
