"""Exceptions: invalid actions, bad configs, a missing or mismatched library."""

import subprocess
import sys

import numpy as np
import pytest

import rocketgym
from helpers import subprocess_env


def test_exception_hierarchy():
    for cls in (rocketgym.ConfigError, rocketgym.InvalidActionError, rocketgym.InvalidArgumentError):
        assert issubclass(cls, rocketgym.RocketGymError) and issubclass(cls, ValueError)
    assert issubclass(rocketgym.StateError, RuntimeError)
    assert issubclass(rocketgym.LibraryError, rocketgym.RocketGymError)


@pytest.mark.parametrize("action", [-1, 16, 1 << 40, 2.0, 1.5, "3", None, np.float32(1), [1], np.array([1, 2])])
def test_invalid_single_actions(action):
    env = rocketgym.RocketTakeoffEnv()
    env.reset(seed=2)
    ref = rocketgym.RocketTakeoffEnv()
    ref.reset(seed=2)
    with pytest.raises(rocketgym.InvalidActionError) as e:
        env.step(action)
    assert "action" in str(e.value)
    assert isinstance(e.value, ValueError)
    # The state is untouched: the next valid step equals a fresh environment's.
    a, b = env.step(3), ref.step(3)
    assert np.array_equal(a[0], b[0]) and a[1:] == b[1:]


@pytest.mark.parametrize("action", [3, np.int64(3), np.uint8(3), np.array(3), True])
def test_valid_single_action_forms(action):
    env = rocketgym.RocketTakeoffEnv()
    env.reset(seed=2)
    env.step(action)


@pytest.mark.parametrize(
    "actions, match",
    [
        (np.array([0, 16, 1], dtype=np.int32), r"actions\[1\] = 16"),
        (np.array([0, 1, -1], dtype=np.int32), r"actions\[2\] = -1"),
        (np.array([0, 1, 2**33], dtype=np.int64), r"actions\[2\]"),
        (np.array([0.0, 1.0, 2.0]), "dtype"),
        ([0, 1], r"shape \(3,\)"),
        (np.zeros(4, dtype=np.int32), r"shape \(3,\)"),
        (np.zeros((3, 1), dtype=np.int32), r"shape \(3,\)"),
    ],
)
def test_invalid_vector_actions(actions, match):
    v = rocketgym.VectorEnv(3)
    obs, _ = v.reset(seed=5)
    before = obs.copy()
    with pytest.raises(rocketgym.InvalidActionError, match=match):
        v.step(actions)
    assert np.array_equal(v.states().astype(np.float32), before[:, :12])  # nothing stepped
    v.close()


def test_bad_config_path(tmp_path):
    missing = tmp_path / "nope.json"
    with pytest.raises(rocketgym.ConfigError) as e:
        rocketgym.RocketTakeoffEnv(str(missing))
    assert str(missing) in str(e.value) and isinstance(e.value, ValueError)
    bad = tmp_path / "bad.json"
    bad.write_text("{ not json")
    with pytest.raises(rocketgym.ConfigError, match="bad.json"):
        rocketgym.RocketTakeoffEnv(bad)  # os.PathLike accepted
    with pytest.raises(rocketgym.ConfigError, match="no such embedded config"):
        rocketgym.VectorEnv(2, "builtin:nope")


def test_bad_config_dict():
    cfg = rocketgym.Model().source
    import json

    d = json.loads(cfg)
    d["rocket"]["mass"] = -1
    with pytest.raises(rocketgym.ConfigError, match=r"<dict>: rocket\.mass: must be positive") as e:
        rocketgym.RocketTakeoffEnv(d)
    assert e.value.code == -5  # RG_ECONFIG
    with pytest.raises(rocketgym.ConfigError, match="rocket"):
        rocketgym.RocketTakeoffEnv({})
    with pytest.raises(rocketgym.ConfigError, match="JSON"):
        rocketgym.RocketTakeoffEnv({"rocket": {"mass": object()}})
    with pytest.raises(rocketgym.ConfigError):
        rocketgym.RocketTakeoffEnv({"rocket": {"mass": float("nan")}})
    with pytest.raises(TypeError):
        rocketgym.RocketTakeoffEnv(3)


def test_bad_vector_arguments():
    with pytest.raises(rocketgym.InvalidArgumentError, match="environments"):
        rocketgym.VectorEnv(0)
    with pytest.raises(rocketgym.InvalidArgumentError, match="threads"):
        rocketgym.VectorEnv(2, num_threads=0)


def _run(code, **env):
    return subprocess.run([sys.executable, "-c", code], env=subprocess_env(**env), capture_output=True, text=True,
                          timeout=60)


def test_missing_library(tmp_path):
    code = ("import rocketgym\n"
            "try:\n    rocketgym.RocketTakeoffEnv()\n"
            "except rocketgym.LibraryError as e:\n    print('LibraryError:', e)\n")
    r = _run(code, ROCKETGYM_LIBRARY=str(tmp_path / "librocketgym.so"))
    assert r.returncode == 0, r.stderr
    assert "LibraryError:" in r.stdout and "ROCKETGYM_LIBRARY" in r.stdout


def test_library_version_mismatch():
    code = ("import rocketgym, rocketgym._lib as L\n"
            "L.__version__ = '99.0.0'\n"
            "try:\n    rocketgym.RocketTakeoffEnv()\n"
            "except rocketgym.LibraryError as e:\n    print('LibraryError:', e)\n")
    r = _run(code)
    assert r.returncode == 0, r.stderr
    assert "LibraryError:" in r.stdout and "99.0.0" in r.stdout and rocketgym.__version__ in r.stdout


def test_import_needs_no_library(tmp_path):
    r = _run("import rocketgym, rocketgym.plot; print('ok')", ROCKETGYM_LIBRARY=str(tmp_path / "none.so"))
    assert r.returncode == 0 and r.stdout.strip() == "ok", r.stderr
