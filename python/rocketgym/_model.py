"""A parsed, validated config (rg_model), shared by the environments made from it."""

import ctypes
import json
import os

import numpy as np

from . import _lib
from ._errors import ConfigError

DEFAULT_CONFIG = "builtin:takeoff"


class Model:
    """An immutable model built from a config.

    ``config`` is None (the default task, ``builtin:takeoff``), a path (str or os.PathLike) to a
    JSON config, ``"builtin:NAME"`` for an embedded one, or a dict holding a config (it is
    serialized with json.dumps and parsed by the library). Raises ConfigError carrying the
    library's message ("FILE: path.to.key: what is wrong") when the config is invalid."""

    def __init__(self, config=None):
        lib = _lib.get()
        self._lib = lib
        self._free = lib.rg_model_free
        self._handle = None
        out = ctypes.c_void_p()
        err = _lib.errbuf()
        if config is None:
            config = DEFAULT_CONFIG
        if isinstance(config, dict):
            try:
                text = json.dumps(config, allow_nan=False).encode()
            except (TypeError, ValueError) as e:
                raise ConfigError(f"<dict>: the config is not JSON-serializable: {e}") from None
            rc = lib.rg_model_parse(text, len(text), b"<dict>", ctypes.byref(out), err, _lib.ERRLEN)
        elif isinstance(config, (str, bytes, os.PathLike)):
            spec = os.fsencode(config)
            if not spec:
                raise ConfigError("config: an empty path")
            rc = lib.rg_model_load(spec, ctypes.byref(out), err, _lib.ERRLEN)
        else:
            raise TypeError(f"config must be None, a path, 'builtin:NAME' or a dict, not {type(config).__name__}")
        _lib.check(rc, err, "config", ConfigError)
        self._handle = out.value
        h = self._handle
        self.label = lib.rg_model_label(h).decode()
        self.obs_size = lib.rg_obs_size(h)
        self.obs_names = tuple(lib.rg_obs_name(h, i).decode() for i in range(self.obs_size))
        lo, hi = ctypes.c_double(), ctypes.c_double()
        low, high = [], []
        for i in range(self.obs_size):
            _lib.check(lib.rg_obs_bounds(h, i, ctypes.byref(lo), ctypes.byref(hi)), None, "rg_obs_bounds")
            low.append(lo.value)
            high.append(hi.value)
        self.obs_low = np.array(low, dtype=np.float32)
        self.obs_high = np.array(high, dtype=np.float32)
        self.action_count = lib.rg_action_count(h)
        self.action_bits = lib.rg_action_bits(h)
        self.engine_names = tuple(lib.rg_model_engine_name(h, i).decode() for i in range(lib.rg_model_engine_count(h)))
        # The engine each action bit fires: action a fires bit b's engine when (a >> b) & 1.
        self.action_engines = tuple(self.engine_names[lib.rg_action_engine(h, b)] for b in range(self.action_bits))
        self.dt = lib.rg_model_dt(h)

    @property
    def handle(self):
        return self._handle

    @property
    def source(self):
        """The config's JSON text exactly as loaded."""
        return self._lib.rg_model_source(self._handle).decode()

    def __del__(self):
        h, self._handle = getattr(self, "_handle", None), None
        if h is not None:
            self._free(h)

    def __repr__(self):
        return f"Model({self.label!r})"


def as_model(config):
    """Returns config if it is already a Model, else a new Model(config)."""
    return config if isinstance(config, Model) else Model(config)
