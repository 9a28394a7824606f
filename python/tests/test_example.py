"""examples/python/random_search.py: runs against the installed package with a short budget, and
the policy it trains beats the idle baseline on held-out episodes."""

import json
import os
import subprocess
import sys

import rocketgym
from rg_testutil import ROOT

SCRIPT = os.path.join(ROOT, "examples", "python", "random_search.py")


def _run(tmp_path, *args):
    r = subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    return r.stdout, json.loads(r.stdout.strip().splitlines()[-1])


def test_random_search_trains_a_policy_that_beats_idle_on_held_out_episodes(tmp_path):
    policy = tmp_path / "policy.json"
    budget = ["--iterations", "30", "--directions", "8", "--top", "4", "--episodes", "16", "--eval-episodes",
              "200", "--seed", "1"]
    out, result = _run(tmp_path, *budget, "--save", str(policy))
    assert "held-out bound fraction" in out
    assert result["episodes"] == 200
    idle = rocketgym.evaluate(rocketgym.baseline_policy("idle"), episodes=200, seed=1)
    assert result["bound_fraction"] > idle["bound_fraction"] + 0.3, (result, idle)
    assert result["success_rate"] > idle["success_rate"]
    # The printed figures are the saved policy's held-out evaluation.
    again = rocketgym.evaluate(str(policy), episodes=200, seed=1)
    assert {k: result[k] for k in again} == again
    # A second run with the same seed trains the same policy: the same figures.
    _, second = _run(tmp_path, *budget)
    assert {k: second[k] for k in again} == again
    assert sorted(os.listdir(tmp_path)) == ["policy.json"]  # no temporary file left behind
