"""Helpers shared by the tests (not fixtures). Imported from the test directory (pytest's
rootdir-relative import of test modules), never from the package's source tree."""

import os

import rocketgym

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILTINS = ("builtin:takeoff", "builtin:takeoff-hard", "builtin:paper")


def assert_installed():
    """The package under test is the installed one, not the source tree's python/rocketgym."""
    src = os.path.join(ROOT, "python", "rocketgym")
    here = os.path.dirname(os.path.abspath(rocketgym.__file__))
    assert os.path.realpath(here) != os.path.realpath(src), f"rocketgym imported from the source tree {here}"


def run_episode(env, policy=lambda obs, t: 0, seed=None):
    """Runs one episode; returns the list of (obs, reward, terminated, truncated, info)."""
    obs, info = env.reset(seed=seed)
    out = [(obs, 0.0, False, False, info)]
    t = 0
    while True:
        obs, r, te, tr, info = env.step(policy(obs, t))
        out.append((obs, r, te, tr, info))
        t += 1
        if te or tr:
            return out
