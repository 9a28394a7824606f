"""bench/throttle_pd.py: the PD law under throttle rules, its full rule the evaluate tool's figures."""

import json
import os
import subprocess
import sys

import pytest

from rg_testutil import ROOT

SCRIPT = os.path.join(ROOT, "bench", "throttle_pd.py")
CONFIG = "builtin:takeoff-gusts"
EPISODES, SEED = 40, 1000


def evaluate_tool():
    """The build's evaluate (ROCKETGYM_BIN_DIR), else the package's, else None."""
    from rocketgym import _tools

    if os.environ.get("ROCKETGYM_BIN_DIR"):
        return os.path.join(os.environ["ROCKETGYM_BIN_DIR"], "evaluate")
    return _tools.tool_path("evaluate") if "evaluate" in _tools.tools() else None


def throttle_pd(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


@pytest.mark.skipif(evaluate_tool() is None, reason="needs the evaluate tool (the package's or ROCKETGYM_BIN_DIR)")
def test_throttle_pd_full_rule_gives_the_evaluate_tools_figures_and_a_lower_level_flies_lower():
    tool = evaluate_tool()
    r = throttle_pd("--config", CONFIG, "--episodes", str(EPISODES), "--seed", str(SEED), "--rules",
                    "full,level0,window:6:11:0", "--json", "--no-check")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["checked_against"] is None and out["levels"] == [0.57, 0.785, 1.0]
    full, floor, window = out["rules"]
    ev = json.loads(subprocess.run([tool, "--baseline", "pd", "--config", CONFIG, "--episodes", str(EPISODES),
                                    "--seed", str(SEED), "--json"], capture_output=True, text=True, check=True).stdout)
    for key in ("mean_return", "mean_bound", "success_rate", "bound_fraction"):
        assert full[key] == ev[key], key
    assert full["failure_rate"] == 1 - ev["success_rate"]
    # The same episodes (the bound is the policy's alone), the floor's throttle flown: less altitude.
    assert floor["mean_bound"] == window["mean_bound"] == full["mean_bound"]
    assert floor["mean_return"] < window["mean_return"] < full["mean_return"]
    # The script's own check of the full rule passes against the same tool, and says so.
    r = throttle_pd("--config", CONFIG, "--episodes", str(EPISODES), "--seed", str(SEED), "--rules", "full",
                    "--evaluate", tool)
    assert r.returncode == 0, r.stderr
    assert "the full rule equals evaluate --baseline pd" in r.stdout
    assert f"| `full` | 1 throughout | {full['bound_fraction']:.4f} | {full['failure_rate']:.4f} | " in r.stdout


@pytest.mark.parametrize("args, message", [
    (["--rules", "level3"], "rule 'level3': L of levelL must be a level's index, 0 to 2 (the levels 0.57, 0.785, 1)"),
    (["--rules", "reactive:x:0"], "rule 'reactive:x:0': TILT must be a number, not 'x'"),
    (["--rules", "window:8:6:0"], "rule 'window:8:6:0': T1 must exceed T0"),
    (["--rules", "hold"], "no rule 'hold' (full, levelL, reactive:TILT:LEVEL, window:T0:T1:LEVEL)"),
    (["--config", "builtin:takeoff"], "builtin:takeoff: action.throttle.levels: the config has no throttle levels"),
    (["--config", "builtin:takeoff-gusts-continuous"], "action.kind: the space is box, not discrete"),
    (["--config", "no-such-config.json"], "no-such-config.json: cannot open"),
    (["--episodes", "0"], "--episodes must be 1 to"),
])
def test_throttle_pd_refuses_bad_rules_and_configs_naming_what_is_wrong(args, message, capsys):
    sys.path.insert(0, os.path.dirname(SCRIPT))
    try:
        import throttle_pd as script
    finally:
        sys.path.pop(0)
    with pytest.raises(SystemExit) as e:
        script.main([*args, "--no-check"])
    err = capsys.readouterr().err
    assert e.value.code == 2 and message in err, err
