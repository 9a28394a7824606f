"""Trained and baseline policies through the library's agents API (include/rocketgym/agents.h)."""

import ctypes
import json
import os

import numpy as np

from . import _lib
from ._errors import ConfigError, InvalidArgumentError, RocketGymError, StateError
from ._model import as_model

__all__ = ["Policy", "load_policy", "baseline_policy", "evaluate", "eval_seed", "save_linear_policy", "has_agents"]

# The keys of evaluate's result: those of the evaluate tool's --json output.
EVAL_KEYS = ("episodes", "mean_return", "std_return", "success_rate", "mean_bound", "bound_fraction",
             "mean_max_altitude")


def has_agents():
    """True when the loaded library has the agents API."""
    return _lib.has_agents()


def _agents():
    lib = _lib.get()
    if not _lib.has_agents():
        raise RocketGymError(f"rocketgym: the library {_lib.library_path()} has no agents API (rg_policy_load)")
    return lib


class Policy:
    """A policy run by the library: ``policy(obs)`` returns the action (an int) for one
    observation; ``policy(obs_batch)`` with shape (n, obs_size) returns an int32 array.

    ``step`` and ``episode_key`` are passed to rg_policy_act: the step of the episode and its
    reset seed. Linear and tabular policies ignore them; the "random" baseline hashes them, and
    open-loop baselines follow ``step``. They default to 0."""

    def __init__(self, handle, model=None):
        lib = _agents()
        self._lib = lib
        self._free = lib.rg_policy_free
        self._handle = handle
        self._model = model  # keeps a Model given to load/baseline alive as long as the policy
        self._act = lib.rg_policy_act
        self.kind = lib.rg_policy_kind(handle).decode()
        m = lib.rg_policy_model(handle)
        self.obs_size = lib.rg_obs_size(m)
        self.action_count = lib.rg_action_count(m)
        self._buf = np.zeros(self.obs_size, dtype=np.float32)
        self._p = self._buf.ctypes.data

    @property
    def handle(self):
        if self._handle is None:
            raise StateError("the policy is closed")
        return self._handle

    def model_handle(self):
        return self._lib.rg_policy_model(self.handle)

    def __call__(self, obs, step=0, episode_key=0):
        h = self.handle
        a = np.asarray(obs, dtype=np.float32)
        if a.shape == (self.obs_size,):
            self._buf[...] = a
            return int(self._act(h, self._p, int(episode_key), int(step)))
        if a.ndim == 2 and a.shape[1] == self.obs_size:
            a = np.ascontiguousarray(a)
            n, p, stride = a.shape[0], a.ctypes.data, a.strides[0]
            steps = np.broadcast_to(np.asarray(step, dtype=np.int64), (n,))
            keys = np.broadcast_to(np.asarray(episode_key, dtype=np.uint64), (n,))
            out = np.empty(n, dtype=np.int32)
            for i in range(n):
                out[i] = self._act(h, p + i * stride, int(keys[i]), int(steps[i]))
            return out
        raise InvalidArgumentError(f"obs must have shape ({self.obs_size},) or (n, {self.obs_size}), got {a.shape}")

    def close(self):
        h, self._handle = getattr(self, "_handle", None), None
        if h is not None:
            self._free(h)
        self._model = None

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass

    def __repr__(self):
        return f"Policy(kind={self.kind!r}, obs_size={self.obs_size}, action_count={self.action_count})"


def load_policy(path, config=None):
    """Loads a policy file written by ``train`` (or save_linear_policy). With config None the
    policy acts in the config embedded in the file; else it must fit config (a path, dict,
    "builtin:NAME" or Model). Raises ConfigError with the library's message on a bad file."""
    lib = _agents()
    model = None if config is None else as_model(config)
    out = ctypes.c_void_p()
    err = _lib.errbuf()
    rc = lib.rg_policy_load(os.fsencode(path), None if model is None else model.handle, ctypes.byref(out), err,
                            _lib.ERRLEN)
    _lib.check(rc, err, f"{os.fsdecode(path)}", ConfigError)
    return Policy(out.value, model)


def baseline_policy(name, config=None):
    """A baseline policy of the library: "idle", "random", "pd", "situation1".."situation4"."""
    lib = _agents()
    model = as_model(config)
    out = ctypes.c_void_p()
    err = _lib.errbuf()
    rc = lib.rg_policy_baseline(model.handle, str(name).encode(), ctypes.byref(out), err, _lib.ERRLEN)
    _lib.check(rc, err, f"baseline {name!r}", ConfigError)
    return Policy(out.value, model)


def eval_seed(seed, j):
    """The reset seed of evaluation episode j (rg_eval_seed)."""
    return int(_agents().rg_eval_seed(int(seed), int(j)))


def evaluate(policy, episodes=100, seed=0, threads=1, config=None, returns=False):
    """Runs ``episodes`` held-out evaluation episodes of ``policy`` (a Policy or a policy file
    path) with rg_evaluate and returns a dict with the evaluate tool's --json keys: episodes,
    mean_return, std_return, success_rate, mean_bound, bound_fraction, mean_max_altitude; with
    ``returns=True`` also "returns", each episode's return (a float64 array). The episodes run
    in the policy's model unless config is given."""
    lib = _agents()
    if not isinstance(policy, Policy):
        policy = load_policy(policy, config)
    episodes, threads = int(episodes), int(threads)
    if episodes < 1 or threads < 1:
        raise InvalidArgumentError(f"evaluate needs episodes >= 1 and threads >= 1 (got {episodes}, {threads})")
    model = None if config is None else as_model(config)
    m = policy.model_handle() if model is None else model.handle
    stats = _lib.EvalStats()
    rets = np.zeros(episodes, dtype=np.float64)
    rc = lib.rg_evaluate(policy.handle, m, episodes, int(seed), threads, ctypes.byref(stats), rets.ctypes.data)
    _lib.check(rc, None, "rg_evaluate", InvalidArgumentError if rc in (-1, -9) else RocketGymError)
    result = {k: getattr(stats, k) for k in EVAL_KEYS}
    result["episodes"] = int(stats.episodes)
    if returns:
        result["returns"] = rets
    return result


def save_linear_policy(path, weights, obs_mean=None, obs_std=None, config=None):
    """Writes a linear policy file (format "rocketgym-policy", version 1) that load_policy and
    the C tools read: action bit b fires when sum_j weights[b, j] (obs_j - mean_j) / std_j > 0.
    ``weights`` has shape (action_bits, obs_size); config is the task (default builtin:takeoff),
    embedded in the file."""
    model = as_model(config)
    w = np.asarray(weights, dtype=np.float64)
    d, bits = model.obs_size, model.action_bits
    if w.shape != (bits, d):
        raise InvalidArgumentError(f"weights must have shape ({bits}, {d}), got {w.shape}")
    mean = np.zeros(d) if obs_mean is None else np.asarray(obs_mean, dtype=np.float64)
    std = np.ones(d) if obs_std is None else np.asarray(obs_std, dtype=np.float64)
    if mean.shape != (d,) or std.shape != (d,) or not np.all(std > 0):
        raise InvalidArgumentError(f"obs_mean and obs_std must have shape ({d},), obs_std positive")
    if not (np.all(np.isfinite(w)) and np.all(np.isfinite(mean)) and np.all(np.isfinite(std))):
        raise InvalidArgumentError("weights, obs_mean and obs_std must be finite")
    doc = {
        "format": "rocketgym-policy",
        "version": 1,
        "kind": "linear",
        "obs_size": d,
        "action_count": model.action_count,
        "action_engines": list(model.action_engines),
        "config": json.loads(model.source),
        "linear": {"weights": w.tolist(), "obs_mean": mean.tolist(), "obs_std": std.tolist()},
        "created_by": "rocketgym (Python) save_linear_policy",
    }
    tmp = f"{os.fspath(path)}.tmp{os.getpid()}"
    with open(tmp, "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")
    os.replace(tmp, path)
    return path
