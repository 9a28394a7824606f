"""Helpers shared by the tests (not fixtures)."""

import os

import rocketgym

PYDIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ROOT = os.path.dirname(PYDIR)


def subprocess_env(**extra):
    """os.environ with PYTHONPATH pointing at python/ and the loaded library pinned."""
    env = dict(os.environ)
    env["PYTHONPATH"] = PYDIR + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    try:
        env.setdefault("ROCKETGYM_LIBRARY", rocketgym.library_path())
    except rocketgym.LibraryError:
        pass
    env.update(extra)
    return env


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
