"""VectorEnv: N environments stepped by the C vector API over persistent numpy buffers."""

import ctypes

import numpy as np

from . import _lib
from ._compat import AUTORESET_NEXT_STEP, Box, Discrete, VectorEnvBase, batch_space, np_random
from ._errors import RG_EINVAL, RG_ERANGE, RG_ESTATE, InvalidActionError, InvalidArgumentError, RocketGymError, StateError
from ._model import as_model
from .env import check_seed

__all__ = ["VectorEnv"]


class VectorEnv(VectorEnvBase):
    """``num_envs`` take-off environments stepped together in C, on ``num_threads`` threads.

    Gymnasium VectorEnv semantics with next-step autoreset (``metadata["autoreset_mode"]``): the
    step after the one that returned terminated or truncated for environment i ignores action i,
    resets environment i (its random stream continues) and returns its first observation with
    reward 0 and both flags False.

    ``reset(seed=s)`` seeds environment i with s + i, so it matches
    ``RocketTakeoffEnv().reset(seed=s + i)`` step for step; ``reset(seed=[s0, s1, ...])`` seeds
    each; ``reset()`` seeds environment i with s' + i for s' drawn from ``self.np_random`` (itself
    seeded by the last integer seed, or from entropy).

    ``step`` returns the persistent buffers the library writes (no copy per step): observations
    (num_envs, obs_size) float32, rewards (num_envs,) float32, terminations and truncations
    (num_envs,) bool. They are overwritten by the next step or reset; pass ``copy=True`` to get
    fresh arrays instead. ``infos`` is an empty dict (next-step autoreset needs no final
    observation); ``states()`` returns every environment's 12-element state.
    """

    metadata = {"autoreset_mode": AUTORESET_NEXT_STEP, "render_modes": []}

    def __init__(self, num_envs, config=None, num_threads=1, copy=False):
        self._handle = None
        self.closed = True
        num_envs, num_threads = int(num_envs), int(num_threads)
        lib = _lib.get()
        self._lib = lib
        self.model = as_model(config)
        m = self.model
        out = ctypes.c_void_p()
        err = _lib.errbuf()
        rc = lib.rg_vec_create(m.handle, num_envs, num_threads, ctypes.byref(out), err, _lib.ERRLEN)
        _lib.check(rc, err, "rg_vec_create", InvalidArgumentError if rc == RG_EINVAL else RocketGymError)
        self._handle = out.value
        self.closed = False
        self._hptr = ctypes.c_void_p(self._handle)
        self._free = lib.rg_vec_free
        self._step_fn = lib.rg_vec_step
        self.num_envs = num_envs
        self.num_threads = lib.rg_vec_threads(self._hptr)
        self.copy = bool(copy)
        self.metadata = dict(type(self).metadata)
        self.render_mode = None
        self.single_observation_space = Box(m.obs_low, m.obs_high, shape=(m.obs_size,), dtype=np.float32)
        self.single_action_space = Discrete(m.action_count)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.obs_names = m.obs_names
        self.action_engines = m.action_engines
        self._n = m.action_count

        # Persistent buffers: the library reads actions and writes the rest in place.
        self._actions = np.zeros(num_envs, dtype=np.int32)
        self._obs = np.zeros((num_envs, m.obs_size), dtype=np.float32)
        self._rewards = np.zeros(num_envs, dtype=np.float32)
        # bool is one byte holding 0 or 1, exactly what the library writes to its uint8 flags.
        self._terminated = np.zeros(num_envs, dtype=np.bool_)
        self._truncated = np.zeros(num_envs, dtype=np.bool_)
        self._seeds = np.zeros(num_envs, dtype=np.uint64)
        self._p_actions = self._actions.ctypes.data
        self._p_obs = self._obs.ctypes.data
        self._p_rewards = self._rewards.ctypes.data
        self._p_terminated = self._terminated.ctypes.data
        self._p_truncated = self._truncated.ctypes.data
        self._started = False

    def reset(self, *, seed=None, options=None):
        """Resets every environment; returns ``(observations, {})``."""
        if self._handle is None:
            raise StateError("reset() on a closed VectorEnv")
        if options and "reset_mask" in options:
            raise ValueError("VectorEnv autoresets on the next step; partial resets (reset_mask) are not supported")
        if seed is None or isinstance(seed, (int, np.integer)):
            if seed is not None:
                seed = check_seed(seed)
                self._np_random, self._np_random_seed = np_random(seed)
            else:
                seed = int(self.np_random.integers(0, 2**63, dtype=np.int64))
            if seed + self.num_envs > 1 << 64:
                raise ValueError(f"seed + num_envs must not exceed 2**64 (seed {seed})")
            rc = self._lib.rg_vec_reset(self._hptr, seed, self._p_obs)
        else:
            seeds = [check_seed(s) for s in seed]
            if len(seeds) != self.num_envs:
                raise ValueError(f"reset(seed=list) needs {self.num_envs} seeds, got {len(seeds)}")
            self._seeds[:] = seeds
            rc = self._lib.rg_vec_reset_seeds(self._hptr, self._seeds.ctypes.data, self._p_obs)
        _lib.check(rc, None, "rg_vec_reset")
        self._rewards[:] = 0
        self._terminated[:] = False
        self._truncated[:] = False
        self._started = True
        return (self._obs.copy() if self.copy else self._obs), {}

    def step(self, actions):
        """Steps every environment: ``(observations, rewards, terminations, truncations, {})``."""
        a = actions
        if a.__class__ is not np.ndarray or a.dtype != np.int32:
            a = self._convert(actions)
        elif a.shape != self._actions.shape:
            raise InvalidActionError(f"actions must have shape ({self.num_envs},), got {a.shape}")
        self._actions[...] = a
        rc = self._step_fn(self._hptr, self._p_actions, self._p_obs, self._p_rewards, self._p_terminated,
                           self._p_truncated)
        if rc:
            self._step_error(rc)
        if self.copy:
            return (self._obs.copy(), self._rewards.copy(), self._terminated.copy(), self._truncated.copy(), {})
        return self._obs, self._rewards, self._terminated, self._truncated, {}

    def close_extras(self, **kwargs):
        h, self._handle = self._handle, None
        if h is not None:
            self._hptr = ctypes.c_void_p(None)
            self._free(h)

    def close(self, **kwargs):
        """Frees the library's vector and joins its threads; may be called more than once."""
        if getattr(self, "closed", True):
            return
        self.close_extras(**kwargs)
        self.closed = True

    def states(self):
        """Every environment's current 12-element state, (num_envs, 12) float64."""
        if self._handle is None:
            raise StateError("states() on a closed VectorEnv")
        out = np.zeros((self.num_envs, 12), dtype=np.float64)
        p, stride, f = out.ctypes.data, out.strides[0], self._lib.rg_vec_state
        for i in range(self.num_envs):
            _lib.check(f(self._hptr, i, p + i * stride, None), None, "rg_vec_state", StateError)
        return out

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass

    def __repr__(self):
        return f"VectorEnv({self.model.label!r}, num_envs={self.num_envs}, num_threads={self.num_threads})"

    # -- internals -----------------------------------------------------------------------------

    def _convert(self, actions):
        a = np.asarray(actions)
        if a.dtype.kind not in "iub":
            raise InvalidActionError(f"actions must be integers of Discrete({self._n}), got dtype {a.dtype}")
        if a.shape != self._actions.shape:
            if a.shape == () and self.num_envs == 1:
                a = a.reshape(1)
            else:
                raise InvalidActionError(f"actions must have shape ({self.num_envs},), got {a.shape}")
        if a.size and (a.min() < 0 or a.max() >= self._n):
            self._bad_action(a)
        return a

    def _bad_action(self, a):
        bad = np.flatnonzero((a < 0) | (a >= self._n))
        i = int(bad[0])
        raise InvalidActionError(
            f"actions[{i}] = {int(a[i])} is outside the action space Discrete({self._n})"
            + (f" ({bad.size} invalid actions)" if bad.size > 1 else ""),
            RG_ERANGE,
        )

    def _step_error(self, rc):
        if self._handle is None:
            raise StateError("step() on a closed VectorEnv", rc)
        if rc == RG_ESTATE:
            raise StateError("step() before reset(): call reset() first", rc)
        if rc == RG_ERANGE:
            self._bad_action(self._actions)
        raise RocketGymError(f"rg_vec_step: {_lib.strerror(rc)}", rc)
