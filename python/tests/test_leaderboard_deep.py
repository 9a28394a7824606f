"""The leaderboard's deep-RL rows, the parts that need neither torch nor Stable-Baselines3: the
evaluation flies the C rows' episodes, the runs are planned from the package's registrations and
resumed per run, the commands are the runner's, and a missing torch is a clear refusal."""

import importlib.util
import json
import os
import subprocess
import sys

import gymnasium
import numpy as np
import pytest

import rocketgym
from rg_testutil import ROOT

sys.path.insert(0, os.path.join(ROOT, "bench"))
import deeprl  # noqa: E402
import leaderboard  # noqa: E402
import leaderboard_deep  # noqa: E402

HAVE_TORCH = importlib.util.find_spec("torch") is not None and importlib.util.find_spec("stable_baselines3") is not None


def ladder():
    """The rungs as evaluate --list-tasks --json gives them."""
    return [{"name": t.name, "config": t.config, "id": t.id, "continuous": form.config, "continuous_id": form.id,
             "summary": t.summary} for t, form in zip(rocketgym.tasks(), rocketgym.tasks(continuous=True))]


def options(results, **more):
    """The leaderboard's options the deep rows read, as leaderboard.py sets them."""
    a = {"results": str(results), "deep_runs": 3, "deep_timesteps": {"ppo": 300000, "sac": 20000}, "deep_algos": ["ppo", "sac"], "eval_episodes": 1000, "eval_base": 1000, "deep_parallel": 1}
    a.update(more)
    return type("Options", (), a)


@pytest.mark.parametrize("seed", [1000, 1002])
def test_deep_evaluation_flies_the_evaluate_tools_episodes_with_its_statistics(seed):
    for task in rocketgym.tasks():
        for policy in (rocketgym.baseline_policy("pd", task.config), rocketgym.baseline_policy("idle", task.config)):
            want = rocketgym.evaluate(policy, episodes=60, seed=seed)
            got = deeprl.held_out(policy, task.id, seed, 60)
            assert got == want, (task.name, policy.kind)


def test_every_registered_rung_gets_ppo_and_a_box_form_gets_sac_too():
    every = ladder()
    jobs = leaderboard_deep.plan(every, every, gymnasium.registry)
    assert [(j["rung"], j["agent"], j["env"]) for j in jobs if j["algo"] == "ppo" and j["agent"] == "ppo"] == [
        (t.name, "ppo", t.id) for t in rocketgym.tasks()]
    for j in jobs:
        assert j["algo"] in deeprl.algos_for(gymnasium.make(j["env"]).action_space)
    assert {j["env"] for j in jobs if j["algo"] == "sac"} == {t.id for t in rocketgym.tasks(continuous=True)}
    # A rung's continuous form is the ladder's (not any id its name begins), where the package
    # registers it; SAC learns on it.
    spec = gymnasium.spec(every[0]["id"])
    rungs = [{"name": "takeoff", "id": "RocketTakeoff-v0", "continuous_id": "RocketTakeoffContinuous-v0"},
             {"name": "takeoff-hard", "id": "RocketTakeoffHard-v0", "continuous_id": "RocketTakeoffHardContinuous-v0"},
             {"name": "takeoff-air", "id": "RocketTakeoffAir-v0", "continuous_id": None}]
    registry = {t["id"]: spec for t in rungs}
    registry.update({"RocketTakeoffHardContinuous-v0": spec, "RocketTakeoffContinuous-v0": spec,
                     "RocketTakeoffHardOther-v0": spec, "CartPole-v1": gymnasium.spec("CartPole-v1")})
    assert leaderboard_deep.forms(rungs, registry) == {
        "takeoff": ["RocketTakeoff-v0", "RocketTakeoffContinuous-v0"],
        "takeoff-hard": ["RocketTakeoffHard-v0", "RocketTakeoffHardContinuous-v0"], "takeoff-air": ["RocketTakeoffAir-v0"]}
    box = gymnasium.spaces.Box(0, 1, (4,), dtype=np.float32)
    space = {"RocketTakeoff-v0": gymnasium.spaces.Discrete(16), "RocketTakeoffHard-v0": gymnasium.spaces.Discrete(16),
             "RocketTakeoffContinuous-v0": box, "RocketTakeoffHardContinuous-v0": box}
    jobs = leaderboard_deep.plan(rungs[1:2], rungs, registry, space.__getitem__)
    assert [(j["rung"], j["agent"], j["algo"], j["env"]) for j in jobs] == [
        ("takeoff-hard", "ppo", "ppo", "RocketTakeoffHard-v0"),
        ("takeoff-hard", "ppo-continuous", "ppo", "RocketTakeoffHardContinuous-v0"),
        ("takeoff-hard", "sac-continuous", "sac", "RocketTakeoffHardContinuous-v0")]


def test_a_deep_run_counts_as_done_by_its_result_alone_and_a_rerun_makes_only_the_missing(tmp_path):
    a = options(tmp_path, deep_runs=2)
    jobs = [{"agent": "ppo", "algo": "ppo", "env": t.id, "rung": t.name} for t in rocketgym.tasks()]
    assert leaderboard_deep.pending(a, jobs) == [(j, k) for j in jobs for k in range(2)]
    # Run 0 of the first finished; run 1 was killed halfway: its model is there, its result not.
    done = tmp_path / jobs[0]["rung"] / "ppo"
    (done / "train-1").mkdir(parents=True)
    (done / "train-1" / "model.zip").write_bytes(b"half")
    (done / "run-0.json").write_text("{}")
    assert leaderboard_deep.pending(a, jobs) == [(jobs[0], 1)] + [(j, k) for j in jobs[1:] for k in range(2)]
    # With every result there, fly starts no run and writes nothing.
    for j in jobs:
        for k in range(2):
            path = tmp_path / j["rung"] / "ppo" / f"run-{k}.json"
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text("{}")
    writes = []
    leaderboard_deep.fly(a, jobs, lambda path, text: writes.append(path))
    assert writes == []


def test_each_deep_agent_keeps_its_settings_so_one_algorithms_budget_changes_alone(tmp_path):
    ppo = {"agent": "ppo-continuous", "algo": "ppo", "env": "RocketTakeoffContinuous-v0", "rung": "takeoff"}
    sac = {"agent": "sac-continuous", "algo": "sac", "env": "RocketTakeoffContinuous-v0", "rung": "takeoff"}
    a = options(tmp_path)
    leaderboard_deep.check(a, [ppo, sac])
    here = {j["agent"]: tmp_path / "takeoff" / j["agent"] for j in (ppo, sac)}
    got = json.loads((here["sac-continuous"] / "deep-settings.json").read_text())
    assert got == {"env": "RocketTakeoffContinuous-v0", "algo": "sac", "class": "SAC", "n_envs": 1, "timesteps": 20000,
                   "eval_episodes": 1000, "eval_base": 1000, "gamma": deeprl.GAMMA}
    for j in (ppo, sac):
        (here[j["agent"]] / "run-0.json").write_text("{}")
    leaderboard_deep.check(a, [ppo, sac])  # the same again: accepted
    # SAC's budget differs: its runs are refused, not mixed, ...
    more = options(tmp_path, deep_timesteps={"ppo": 300000, "sac": 100000})
    with pytest.raises(SystemExit, match=r"takeoff/sac-continuous holds runs of .*'timesteps': 20000.*not .*"
                                         r"'timesteps': 100000.*move it aside, or give another --results"):
        leaderboard_deep.check(more, [ppo, sac])
    # ... but PPO's runs are its own: with SAC's moved aside, both are accepted.
    here["sac-continuous"].rename(tmp_path / "takeoff" / "sac-20000")
    leaderboard_deep.check(more, [ppo, sac])
    assert json.loads((here["sac-continuous"] / "deep-settings.json").read_text())["timesteps"] == 100000
    assert json.loads((here["ppo-continuous"] / "deep-settings.json").read_text())["timesteps"] == 300000
    # Runs without their settings are refused (as are those of a results directory from before
    # each agent kept its own, with one RESULTS/deep-settings.json for every agent).
    (here["ppo-continuous"] / "deep-settings.json").unlink()
    (tmp_path / "deep-settings.json").write_text("{}")
    with pytest.raises(SystemExit, match=r"takeoff/ppo-continuous holds runs without their deep-settings.json"):
        leaderboard_deep.check(more, [ppo])


@pytest.mark.parametrize("text", ["{\"episodes\": 50", "\xff\xfe", ""])
def test_a_settings_file_that_is_not_json_is_named_not_a_traceback(tmp_path, text):
    sac = {"agent": "sac-continuous", "algo": "sac", "env": "RocketTakeoffContinuous-v0", "rung": "takeoff"}
    c_file, deep_file = tmp_path / "settings.json", tmp_path / "takeoff" / "sac-continuous" / "deep-settings.json"
    deep_file.parent.mkdir(parents=True)
    for path in (c_file, deep_file):
        path.write_bytes(text.encode("latin-1"))
    a = options(tmp_path, episodes=50000)
    with pytest.raises(SystemExit, match=rf"^leaderboard: {c_file}: not a settings file \(.*\): move it aside"):
        leaderboard.check_settings(a)
    with pytest.raises(SystemExit, match=rf"^leaderboard: {deep_file}: not a settings file \(.*\): move it aside"):
        leaderboard_deep.check(a, [sac])
    assert c_file.read_bytes() == deep_file.read_bytes() == text.encode("latin-1")  # left as found


# A stand-in for bench/deeprl.py where the tests need no training: it marks its start, waits up to
# WAIT s for another run's start (seeing one if they run at once), exits 3 if its seed is FAIL, and
# prints the runner's last line, its success rate 1 if it saw another run.
FAKE_RUNNER = """
import json, os, sys, time
seed, out, fail, wait = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
here = os.path.dirname(out)
open(os.path.join(here, "started-" + seed), "w").close()
end = time.monotonic() + wait
while time.monotonic() < end and not any(f.startswith("started-") and f != "started-" + seed for f in os.listdir(here)):
    time.sleep(0.01)
seen = any(f.startswith("started-") and f != "started-" + seed for f in os.listdir(here))
if seed == fail:
    print("failed on purpose", file=sys.stderr)
    sys.exit(3)
print(json.dumps({"bound_fraction": 0.5, "success_rate": 1.0 if seen else 0.0, "train": {}}))
"""


def fake_runs(monkeypatch, fail="none", wait=0):
    def command(a, job, train_seed, eval_seed, run_name):
        run_dir = os.path.join(a.results, job["rung"], job["agent"], run_name)
        return [sys.executable, "-c", FAKE_RUNNER, train_seed, run_dir, fail, str(wait)], run_dir
    monkeypatch.setattr(leaderboard_deep, "command", command)


def test_deep_runs_in_parallel_all_finish_and_a_failure_stops_the_ones_not_started(tmp_path, monkeypatch):
    jobs = [{"agent": "ppo", "algo": "ppo", "env": "RocketTakeoff-v0", "rung": "takeoff"}]
    fake_runs(monkeypatch, wait=10)
    a = options(tmp_path / "two", deep_runs=3, deep_parallel=2)
    leaderboard_deep.fly(a, jobs, leaderboard.write_atomic)
    got = [json.loads((tmp_path / "two" / "takeoff" / "ppo" / f"run-{k}.json").read_text()) for k in range(3)]
    assert [r["run"] for r in got] == [0, 1, 2]
    assert got[0]["failure_rate"] == 0.0 and got[1]["failure_rate"] == 0.0  # runs 0 and 1 ran at once
    # One at a time, a failed run exits naming its log; the run before it keeps its result and
    # the one after it does not start.
    fake_runs(monkeypatch, fail="1")
    a = options(tmp_path / "one", deep_runs=3, deep_parallel=1)
    with pytest.raises(SystemExit, match=r"exited 3: see .*takeoff/ppo/train-1\.log"):
        leaderboard_deep.fly(a, jobs, leaderboard.write_atomic)
    here = tmp_path / "one" / "takeoff" / "ppo"
    assert "failed on purpose" in (here / "train-1.log").read_text()
    assert sorted(p.name for p in here.glob("run-*.json")) == ["run-0.json"]
    assert not (here / "started-2").exists()
    assert leaderboard_deep.pending(a, jobs) == [(jobs[0], 1), (jobs[0], 2)]
    with pytest.raises(SystemExit):
        leaderboard.options(["--deep-parallel", "0"])
    assert leaderboard.options(["--deep", "--deep-parallel", "2"]).deep_parallel == 2


def test_a_deep_rows_command_is_the_runners_with_the_c_rows_evaluation_seeds(tmp_path):
    a = options(tmp_path)
    job = {"agent": "ppo", "algo": "ppo", "env": "RocketTakeoffHard-v0", "rung": "takeoff-hard"}
    assert leaderboard_deep.loop_command(a, job) == (
        "for s in $(seq 0 2); do bench/deeprl.py --env RocketTakeoffHard-v0 --algo ppo --timesteps 300000 "
        "--seed $s --eval-seed $((1000 + s)) --eval-episodes 1000 --out takeoff-hard/ppo/train-$s; done")
    # Run 2's command, as the runner reads it.
    cmd, run_dir = leaderboard_deep.command(a, job, "2", "1002", "train-2")
    assert cmd[:2] == [sys.executable, os.path.join(ROOT, "bench", "deeprl.py")]
    got = deeprl.options(cmd[2:])
    assert (got.env, got.algo, got.timesteps, got.seed, got.eval_seed, got.eval_episodes, got.out) == (
        "RocketTakeoffHard-v0", "ppo", 300000, 2, 1002, 1000, run_dir)
    assert run_dir == str(tmp_path / "takeoff-hard" / "ppo" / "train-2")


def test_deep_budgets_are_one_for_every_algorithm_or_each_its_own_and_an_unknown_one_is_refused():
    assert list(leaderboard.DEEP_TIMESTEPS) == list(deeprl.ALGOS)
    assert leaderboard.budgets("5000") == {k: 5000 for k in deeprl.ALGOS}
    assert leaderboard.budgets("sac=20000") == dict(leaderboard.DEEP_TIMESTEPS, sac=20000)
    b = {"ppo": 300000, "sac": 20000}
    assert leaderboard.budgets(leaderboard.budgets_text(b)) == b
    a = leaderboard.options(["--deep-timesteps", "ppo=300000,sac=20000"])
    assert a.deep_timesteps == b
    job = {"agent": "sac-continuous", "algo": "sac", "env": "RocketTakeoffContinuous-v0", "rung": "takeoff"}
    assert "--timesteps 20000 " in leaderboard_deep.loop_command(a, job)
    for bad in ("td3=10", "ppo=many", "ppo=0", "0"):
        with pytest.raises(SystemExit):
            leaderboard.options(["--deep-timesteps", bad])
    # A board in pieces: the algorithms picked, in the board's command.
    a = leaderboard.options(["--deep", "--deep-algos", "ppo"])
    assert a.deep_algos == ["ppo"] and "--deep --deep-algos ppo --deep-runs 3" in leaderboard.deep_options_text(a)
    assert "--deep-algos" not in leaderboard.deep_options_text(leaderboard.options(["--deep"]))
    with pytest.raises(SystemExit):
        leaderboard.options(["--deep-algos", "ppo,td3"])


def run_deeprl(*args):
    return subprocess.run([sys.executable, os.path.join(ROOT, "bench", "deeprl.py"), *args], capture_output=True,
                          text=True)


def test_the_runner_refuses_an_algorithm_for_another_action_space_and_an_unknown_id(tmp_path):
    common = ("--timesteps", "10", "--seed", "0", "--eval-seed", "1000", "--eval-episodes", "1", "--out", str(tmp_path))
    r = run_deeprl("--env", "RocketTakeoff-v0", "--algo", "sac", *common)
    assert r.returncode == 2 and "--algo sac does not learn on RocketTakeoff-v0's Discrete(16)" in r.stderr
    r = run_deeprl("--env", "CartPole-v1", "--algo", "ppo", *common)
    assert r.returncode == 2 and "is not an id the rocketgym package registers" in r.stderr
    assert run_deeprl("--help").returncode == 0


@pytest.mark.skipif(HAVE_TORCH, reason="checks the refusal without torch")
def test_the_runner_without_torch_exits_2_saying_what_it_needs(tmp_path):
    r = run_deeprl("--env", "RocketTakeoff-v0", "--algo", "ppo", "--timesteps", "10", "--seed", "0", "--eval-seed",
                   "1000", "--eval-episodes", "1", "--out", str(tmp_path / "run"))
    assert r.returncode == deeprl.EXIT_MISSING
    assert "needs torch and stable-baselines3 (bench/requirements-deeprl.txt)" in r.stderr
    assert not (tmp_path / "run").exists()


def test_the_board_states_the_deep_runs_budget_and_times(tmp_path):
    a = options(tmp_path, deep_runs=2)
    jobs = [{"agent": "ppo", "algo": "ppo", "env": "RocketTakeoff-v0", "rung": "takeoff"}]
    for k, secs in enumerate((300.0, 420.0)):
        path = tmp_path / "takeoff" / "ppo" / f"run-{k}.json"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps({"train": {"seconds": secs, "cpu_seconds": secs / 3,
                                              "versions": {"stable-baselines3": "2.9.2"}}}))
    text = "\n".join(leaderboard_deep.markdown(a, jobs))
    assert "`--deep --deep-runs 2 --deep-timesteps ppo=300000,sac=20000`" in text
    assert "for 300000 environment steps (PPO) with" in text and "PPO from 8 environments" in text
    assert "300 to 420 s of wall time per run (mean 360 s; 100 to 140 s of CPU time)" in text
    assert "SAC on the continuous ones (none registered)" in text
