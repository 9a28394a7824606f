"""RocketTakeoffEnv: one randomized 6-DOF rocket take-off, with Gymnasium's Env contract."""

import ctypes
import operator

import numpy as np

from . import _lib
from ._compat import Box, Discrete, EnvBase
from ._errors import RG_EINVAL, RG_ERANGE, RG_ESTATE, InvalidActionError, InvalidArgumentError, RocketGymError, StateError
from ._model import as_model

__all__ = ["RocketTakeoffEnv", "INT_INFO_FIELDS"]

# Info fields that hold integers (the flat API carries every field as a double).
INT_INFO_FIELDS = frozenset(("fired", "steps", "failure", "episodes"))
_U64 = 1 << 64


def check_seed(seed):
    """Returns seed as a Python int in [0, 2^64), or raises ValueError/TypeError."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise TypeError(f"seed must be an integer or None, not {type(seed).__name__}")
    seed = int(seed)
    if not 0 <= seed < _U64:
        raise InvalidArgumentError(f"seed must be in [0, 2**64), got {seed}")
    return seed


def entropy_seed():
    """A 64-bit seed drawn from the operating system's entropy."""
    return int(np.random.SeedSequence().entropy) & (_U64 - 1)


class RocketTakeoffEnv(EnvBase):
    """The randomized rocket take-off task through the C library (one environment).

    ``config`` is None (the default task, ``builtin:takeoff``), a config path, ``"builtin:NAME"``
    or a dict; ``render_mode`` is None or ``"ansi"`` (``render()`` returns one line of text).

    Observations are float32 vectors (``observation_space``, bounds from the library); actions are
    ``Discrete(2**k)`` bitmasks over the k controllable engines (bit b fires
    ``action_engines[b]``). ``step`` returns ``(obs, reward, terminated, truncated, info)``; the
    episode truncates itself at its sampled horizon. ``info`` holds the library's info fields
    (altitude, max_altitude, time, tilt, bound, horizon, episode_return, fired, steps, failure,
    episodes). Stepping after ``terminated`` or ``truncated`` without a reset raises StateError.
    """

    metadata = {"render_modes": ["ansi"], "render_fps": 10}

    def __init__(self, config=None, render_mode=None):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or one of {self.metadata['render_modes']}, not {render_mode!r}")
        self._handle = None
        lib = _lib.get()
        self._lib = lib
        self.model = as_model(config)
        m = self.model
        out = ctypes.c_void_p()
        err = _lib.errbuf()
        _lib.check(lib.rg_env_create(m.handle, ctypes.byref(out), err, _lib.ERRLEN), err, "rg_env_create")
        self._handle = out.value
        self._free = lib.rg_env_free
        self.render_mode = render_mode
        self.metadata = dict(type(self).metadata, render_fps=max(1, round(1.0 / m.dt)))
        self.observation_space = Box(m.obs_low, m.obs_high, shape=(m.obs_size,), dtype=np.float32)
        self.action_space = Discrete(m.action_count)
        self.obs_names = m.obs_names
        self.action_engines = m.action_engines

        nf = lib.rg_info_field_count()
        self.info_fields = tuple(lib.rg_info_field_name(i).decode() for i in range(nf))
        self._ints = tuple(n for n in self.info_fields if n in INT_INFO_FIELDS)
        # Persistent buffers the library writes: the observation, and the flat record.
        self._obs_buf = (ctypes.c_float * m.obs_size)()
        self._obs = np.frombuffer(self._obs_buf, dtype=np.float32)
        self._out = (ctypes.c_double * (3 + nf))()
        self._obs_ptr = ctypes.c_void_p(ctypes.addressof(self._obs_buf))
        self._out_ptr = ctypes.c_void_p(ctypes.addressof(self._out))
        self._step_flat = lib.rg_env_step_flat
        self._hptr = ctypes.c_void_p(self._handle)
        self._n = m.action_count
        self._started = False
        self._info = None

    # -- Gymnasium API -----------------------------------------------------------------------

    def reset(self, *, seed=None, options=None):
        """Starts an episode. ``reset(seed=s)`` seeds the library's environment with s (and
        ``self.np_random``); ``reset()`` continues the environment's random stream; the first
        reset without a seed seeds it from the operating system's entropy. ``options`` is
        accepted and ignored. Returns ``(obs, info)``."""
        if self._handle is None:
            raise StateError("reset() on a closed environment")
        if seed is not None:
            seed = check_seed(seed)
        super().reset(seed=seed)
        reseed = 1
        if seed is None:
            if self._started:
                reseed, seed = 0, 0
            else:
                seed = entropy_seed()
        rc = self._lib.rg_env_reset_flat(self._hptr, reseed, seed, self._obs_ptr, self._out_ptr)
        _lib.check(rc, None, "rg_env_reset")
        self._started = True
        info = self._make_info(self._out[:], 0)
        self._info = info
        return self._obs.copy(), info

    def step(self, action):
        """Advances one step: ``(obs, reward, terminated, truncated, info)``."""
        if action.__class__ is not int:
            action = self._coerce(action)
        if not 0 <= action < self._n:
            raise InvalidActionError(f"action {action} is outside the action space Discrete({self._n})", RG_ERANGE)
        rc = self._step_flat(self._hptr, action, self._obs_ptr, self._out_ptr)
        if rc:
            self._step_error(rc, action)
        v = self._out[:]
        info = dict(zip(self.info_fields, v[3:]))
        for k in self._ints:
            info[k] = int(info[k])
        self._info = info
        return self._obs.copy(), v[0], v[1] != 0.0, v[2] != 0.0, info

    def render(self):
        """With render_mode "ansi": one line describing the current state; else None."""
        if self.render_mode is None:
            return None
        i = self._info
        if i is None:
            return "RocketTakeoffEnv: not reset"
        fired = [e for b, e in enumerate(self.model.engine_names) if (i["fired"] >> b) & 1]
        failure = self._lib.rg_failure_name(i["failure"]).decode()
        return (
            f"t={i['time']:6.2f} s  altitude={i['altitude']:9.3f} m  max={i['max_altitude']:9.3f} m  "
            f"tilt={i['tilt']:.4f} rad  return={i['episode_return']:9.3f} m  bound={i['bound']:9.3f} m  "
            f"fired={','.join(fired) or '-'}  failure={failure}"
        )

    def close(self):
        """Frees the library's environment; may be called more than once."""
        h, self._handle = self._handle, None
        if h is not None:
            self._hptr = ctypes.c_void_p(None)
            self._free(h)
        super().close()

    # -- extras --------------------------------------------------------------------------------

    def state(self):
        """The current 12-element state (x, y, z, vx, vy, vz, psi, theta, phi, dpsi, dtheta, dphi)
        in double precision."""
        buf = np.zeros(12, dtype=np.float64)
        rc = self._lib.rg_env_state(self._hptr, buf.ctypes.data, None)
        if rc == RG_EINVAL and self._handle is None:
            raise StateError("state() on a closed environment", rc)
        _lib.check(rc, None, "rg_env_state", StateError)
        return buf

    def failure_name(self, code):
        """The name of an info["failure"] code: "none", "tilt", "crash" or "nonfinite"."""
        return self._lib.rg_failure_name(int(code)).decode()

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass

    def __repr__(self):
        return f"RocketTakeoffEnv({self.model.label!r})"

    # -- internals -----------------------------------------------------------------------------

    def _make_info(self, v, offset):
        info = dict(zip(self.info_fields, v[offset:]))
        for k in self._ints:
            info[k] = int(info[k])
        return info

    def _coerce(self, action):
        try:
            if isinstance(action, (float, np.floating)) or (
                isinstance(action, np.ndarray) and action.dtype.kind not in "iub"
            ):
                raise TypeError
            return operator.index(action)
        except TypeError:
            raise InvalidActionError(
                f"action must be an integer of Discrete({self._n}), not {action!r}", RG_ERANGE
            ) from None

    def _step_error(self, rc, action):
        if self._handle is None:
            raise StateError("step() on a closed environment", rc)
        if rc == RG_ESTATE:
            if not self._started:
                raise StateError("step() before reset(): call reset() first", rc)
            raise StateError(
                "step() after the episode ended (terminated or truncated): call reset() first", rc
            )
        if rc == RG_ERANGE:
            raise InvalidActionError(f"action {action} is outside the action space Discrete({self._n})", rc)
        raise RocketGymError(f"rg_env_step: {_lib.strerror(rc)}", rc)
