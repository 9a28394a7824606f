"""A parsed, validated config (rg_model), shared by the environments made from it."""

import json
import os

import numpy as np

from ._errors import ConfigError
from ._lib import _core

DEFAULT_CONFIG = "builtin:takeoff"


def _dumps(config):
    """The JSON text of a config dict; ConfigError for anything JSON cannot hold."""
    try:
        return json.dumps(config, allow_nan=False).encode()
    except (TypeError, ValueError, RecursionError) as e:
        raise ConfigError(f"<dict>: the config is not JSON-serializable: {e}") from None


def _path_bytes(config):
    """A path (str, bytes or os.PathLike) as bytes for the library, the way open() takes it."""
    try:
        spec = os.fsencode(config)
    except (TypeError, UnicodeError) as e:
        raise ConfigError(f"config: not a usable path: {e}") from None
    if not spec:
        raise ConfigError("config: an empty path")
    if b"\0" in spec:
        raise ConfigError(f"config: the path {os.fsdecode(spec)!r} holds a NUL byte")
    return spec


class Model:
    """An immutable model built from a config.

    ``config`` is None (the default task, ``builtin:takeoff``), a path (str, bytes or
    os.PathLike) to a JSON config, ``"builtin:NAME"`` for an embedded one, or a dict holding a
    config (serialized with json.dumps and parsed by the library). Raises ConfigError carrying
    the library's message ("FILE: path.to.key: what is wrong") when the config is invalid.
    Models pickle and copy by their config text."""

    def __init__(self, config=None):
        if config is None:
            config = DEFAULT_CONFIG
        if isinstance(config, dict):
            core = _core.model_parse(_dumps(config), b"<dict>")
        elif isinstance(config, (str, bytes, os.PathLike)):
            spec = _path_bytes(config)
            if spec.startswith(b"builtin:") and spec[8:].decode("utf-8", "replace") not in _core.BUILTINS:
                raise ConfigError(f"{os.fsdecode(spec)}: no such embedded config (the embedded ones: "
                                  f"{', '.join('builtin:' + b for b in _core.BUILTINS)})")
            core = _core.model_load(spec)
        else:
            raise TypeError(f"config must be None, a path, 'builtin:NAME' or a dict, not {type(config).__name__}")
        self._init(core)

    def _init(self, core):
        self._core = core
        d = core.describe()
        self.label = d["label"]
        self.source = d["source"]
        self.obs_size = d["obs_size"]
        self.obs_names = d["obs_names"]
        self.obs_low = np.array(d["obs_low"], dtype=np.float32)
        self.obs_high = np.array(d["obs_high"], dtype=np.float32)
        self.engine_names = d["engine_names"]
        # The library's description of the action space (rg_action_space): kind ("discrete"; a
        # "box" later), count, dims, and per dimension its names, engines, low and high.
        self.action_space = d["action_space"]
        s = self.action_space
        # Of a discrete space: 2**bits actions, action a firing bit b's engine when (a >> b) & 1.
        self.action_count = s["count"]
        self.action_bits = s["dims"]
        self.action_engines = s["names"]
        self.dt = d["dt"]
        self.max_steps = d["max_steps"]  # the longest episode the config allows, in steps
        self.precision = d["precision"]  # "double" or "single": how the environments integrate

    @classmethod
    def from_source(cls, source, label):
        """The model of config text ``source`` labelled ``label`` (how models unpickle)."""
        m = cls.__new__(cls)
        m._init(_core.model_parse(source.encode("utf-8", "surrogateescape"), label.encode("utf-8", "surrogateescape")))
        return m

    @classmethod
    def _wrap(cls, core):
        m = cls.__new__(cls)
        m._init(core)
        return m

    def __reduce__(self):
        return (Model.from_source, (self.source, self.label))

    def __deepcopy__(self, memo):
        return self  # immutable

    def __copy__(self):
        return self

    def __repr__(self):
        return f"Model({self.label!r})"


def as_model(config):
    """Returns config if it is already a Model, else a new Model(config)."""
    return config if isinstance(config, Model) else Model(config)
