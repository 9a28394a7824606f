"""The C tools in the installed package: `rocketgym TOOL ...` and `python -m rocketgym TOOL ...`
run the same executables as a CMake build's bin/ (same options, outputs and exit status), so
a pip-only user has train and evaluate, and what train writes loads in Python."""

import json
import os
import shutil
import subprocess
import sys

import pytest

import rocketgym
from rocketgym import _tools

TOOLS = ("bench", "evaluate", "linearize", "sensitivity", "simulate", "train")
# The console script pip installs beside the interpreter of this environment.
SCRIPT = os.path.join(os.path.dirname(sys.executable), "rocketgym")
WAYS = {"script": [SCRIPT], "module": [sys.executable, "-m", "rocketgym"]}


def run(way, *args, cwd=None):
    return subprocess.run([*WAYS[way], *args], capture_output=True, text=True, timeout=300, cwd=cwd)


def test_the_package_ships_every_tool_inside_itself():
    assert tuple(_tools.tools()) == TOOLS
    pkg = os.path.dirname(os.path.realpath(rocketgym.__file__))
    for t in TOOLS:
        assert os.path.realpath(_tools.tool_path(t)).startswith(pkg + os.sep)


@pytest.mark.parametrize("way", WAYS)
def test_help_lists_the_tools_and_each_tool_answers_help_and_version(way):
    r = run(way, "--help")
    assert r.returncode == 0 and ", ".join(TOOLS) in r.stdout, r
    r = run(way)
    assert r.returncode == 2 and "usage: rocketgym TOOL" in r.stderr
    r = run(way, "--version")
    assert r.returncode == 0 and r.stdout.strip() == f"rocketgym {rocketgym.__version__}"
    for t in TOOLS:
        r = run(way, t, "--help")
        assert r.returncode == 0 and r.stdout.startswith(f"Usage: {t}"), (t, r.stderr)
        r = run(way, t, "--version")
        assert r.returncode == 0 and rocketgym.__version__ in r.stdout, (t, r)


@pytest.mark.parametrize("way", WAYS)
def test_an_unknown_tool_and_a_tools_bad_option_exit_2_with_the_tools_message(way):
    r = run(way, "trian")
    assert r.returncode == 2 and r.stderr == f"rocketgym: no tool 'trian' (the tools: {', '.join(TOOLS)})\n"
    r = run(way, "train", "--episodes", "0")
    assert r.returncode == 2 and r.stderr.startswith("train: --episodes: 0 is out of range"), r


def test_train_then_evaluate_through_the_package_and_load_the_policy_in_python(tmp_path):
    r = run("script", "train", "--episodes", "3000", "--quiet", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    run_dir = tmp_path / "runs" / "linear-0"  # the default --out, as the README's blocks read it
    assert sorted(f for f in os.listdir(run_dir) if f != ".lock") == ["policy.json", "progress.csv", "schedules.json",
                                                                     "summary.json"]
    policy = rocketgym.load_policy(str(run_dir / "policy.json"))
    r = run("module", "evaluate", "--policy", str(run_dir / "policy.json"), "--episodes", "200", "--json",
            cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    printed = json.loads(r.stdout)
    ours = rocketgym.evaluate(policy, episodes=200)
    assert {k: printed[k] for k in ours} == ours  # the same C evaluation, through the tool and the binding


@pytest.mark.skipif(not os.environ.get("ROCKETGYM_BIN_DIR"), reason="ROCKETGYM_BIN_DIR (a CMake build's tools) unset")
def test_the_packaged_train_writes_the_same_bytes_as_the_cmake_builds(tmp_path):
    outs = {}
    for name, cmd in (("package", [SCRIPT, "train"]), ("build", [os.path.join(os.environ["ROCKETGYM_BIN_DIR"], "train")])):
        out = tmp_path / name
        r = subprocess.run([*cmd, "--episodes", "2000", "--seed", "3", "--quiet", "--out", str(out)],
                           capture_output=True, text=True, timeout=300)
        assert r.returncode == 0, r.stderr
        outs[name] = {f: (out / f).read_bytes() for f in sorted(os.listdir(out)) if f != ".lock"}  # .lock: a pid
    assert len(outs["build"]) == 4 and outs["package"] == outs["build"]


def test_no_compiler_is_needed_on_the_path():
    # CI runs the tests of the installed wheel with only its virtual environment on PATH.
    if os.environ.get("ROCKETGYM_WHEEL_TEST"):
        assert shutil.which("cc") is None and shutil.which("cmake") is None, os.environ.get("PATH")
    else:
        pytest.skip("not the wheel test (ROCKETGYM_WHEEL_TEST unset)")


def test_the_package_holds_each_shared_library_once_under_its_soname():
    pkg = os.path.dirname(os.path.realpath(rocketgym.__file__))
    libs = sorted(f for f in os.listdir(pkg) if f.startswith("librocketgym"))
    so = ".so." + rocketgym.__version__.split(".")[0]  # the SONAME carries the major version
    expected = ["librocketgym" + so, "librocketgym_agents" + so]
    if rocketgym._core.HAVE_RENDER:
        expected.insert(2, "librocketgym_render" + so)
    assert libs == expected  # no librocketgym.so.1.0.0 beside librocketgym.so.1
    assert rocketgym.library_path() == os.path.join(pkg, "librocketgym" + so) or os.environ.get("ROCKETGYM_LIBRARY")
