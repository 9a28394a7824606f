"""Smoke test of examples/python/random_search.py with a tiny budget."""

import json
import os
import subprocess
import sys

from helpers import ROOT, subprocess_env


def test_random_search_smoke(tmp_path):
    script = os.path.join(ROOT, "examples", "python", "random_search.py")
    policy = tmp_path / "policy.json"
    r = subprocess.run(
        [sys.executable, script, "--iterations", "3", "--directions", "2", "--top", "1", "--episodes", "4",
         "--eval-episodes", "8", "--save", str(policy)],
        env=subprocess_env(), capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    result = json.loads(r.stdout.strip().splitlines()[-1])
    assert result["episodes"] == 8
    assert 0.0 <= result["success_rate"] <= 1.0
    assert isinstance(result["bound_fraction"], float)
    assert "held-out bound fraction" in r.stdout
    assert policy.stat().st_size > 0
