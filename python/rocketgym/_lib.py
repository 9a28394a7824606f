"""Finding, loading and declaring the shared library librocketgym.so (ctypes, no extension).

The library is searched, in order:
  1. the path in the environment variable ROCKETGYM_LIBRARY (an error if it does not load);
  2. next to this package (rocketgym/librocketgym.so, then rocketgym/librocketgym.so.0);
  3. the source tree's build directory: <package>/../../build/lib/librocketgym.so;
  4. the system loader (librocketgym.so.0, as installed).
It is loaded on first use, not on import, so `python3 -m rocketgym.plot` needs no library. Its
version (rg_version) must equal the package's __version__.
"""

import ctypes
import os
import threading

from ._errors import LibraryError, RocketGymError
from ._version import __version__

ERRLEN = 512  # RG_ERRLEN: holds any message the library writes

_c_int, _c_int32, _c_uint32, _c_int64 = ctypes.c_int, ctypes.c_int32, ctypes.c_uint32, ctypes.c_int64
_c_uint64, _c_double, _c_size_t = ctypes.c_uint64, ctypes.c_double, ctypes.c_size_t
_vp, _cp = ctypes.c_void_p, ctypes.c_char_p
_pvp, _pd = ctypes.POINTER(ctypes.c_void_p), ctypes.POINTER(ctypes.c_double)


class EvalStats(ctypes.Structure):
    """rg_eval_stats of include/rocketgym/agents.h, fields in the header's order."""

    _fields_ = [
        ("episodes", ctypes.c_int32),
        ("mean_return", ctypes.c_double),
        ("std_return", ctypes.c_double),
        ("mean_max_altitude", ctypes.c_double),
        ("success_rate", ctypes.c_double),
        ("mean_bound", ctypes.c_double),
        ("bound_fraction", ctypes.c_double),
    ]


# int32 + 4 bytes of padding + 6 doubles on every ABI the library supports (there is no size query
# for rg_eval_stats in the C API, so this is checked against the layout the header implies).
assert ctypes.sizeof(EvalStats) == 56, ctypes.sizeof(EvalStats)

# name: (restype, argtypes). Every function the bindings call.
_PROTOTYPES = {
    "rg_version": (_cp, []),
    "rg_strerror": (_cp, [_c_int]),
    "rg_model_load": (_c_int, [_cp, _pvp, _cp, _c_size_t]),
    "rg_model_parse": (_c_int, [_cp, _c_size_t, _cp, _pvp, _cp, _c_size_t]),
    "rg_model_free": (None, [_vp]),
    "rg_model_label": (_cp, [_vp]),
    "rg_model_source": (_cp, [_vp]),
    "rg_model_engine_count": (_c_int, [_vp]),
    "rg_model_engine_name": (_cp, [_vp, _c_int]),
    "rg_model_dt": (_c_double, [_vp]),
    "rg_obs_size": (_c_int, [_vp]),
    "rg_obs_name": (_cp, [_vp, _c_int]),
    "rg_obs_bounds": (_c_int, [_vp, _c_int, _pd, _pd]),
    "rg_action_count": (_c_int, [_vp]),
    "rg_action_bits": (_c_int, [_vp]),
    "rg_action_engine": (_c_int, [_vp, _c_int]),
    "rg_failure_name": (_cp, [_c_int]),
    "rg_info_size": (_c_size_t, []),
    "rg_info_field_count": (_c_int, []),
    "rg_info_field_name": (_cp, [_c_int]),
    "rg_env_create": (_c_int, [_vp, _pvp, _cp, _c_size_t]),
    "rg_env_free": (None, [_vp]),
    "rg_env_step_flat": (_c_int, [_vp, _c_int32, _vp, _vp]),
    "rg_env_reset_flat": (_c_int, [_vp, _c_int, _c_uint64, _vp, _vp]),
    "rg_env_state": (_c_int, [_vp, _vp, _vp]),
    "rg_vec_create": (_c_int, [_vp, _c_int, _c_int, _pvp, _cp, _c_size_t]),
    "rg_vec_free": (None, [_vp]),
    "rg_vec_size": (_c_int, [_vp]),
    "rg_vec_threads": (_c_int, [_vp]),
    "rg_vec_set_autoreset": (_c_int, [_vp, _c_int]),
    "rg_vec_reset": (_c_int, [_vp, _c_uint64, _vp]),
    "rg_vec_reset_seeds": (_c_int, [_vp, _vp, _vp]),
    "rg_vec_step": (_c_int, [_vp, _vp, _vp, _vp, _vp, _vp]),
    "rg_vec_state": (_c_int, [_vp, _c_int, _vp, _vp]),
}

# The agents API (include/rocketgym/agents.h): optional, checked with has_agents().
_AGENT_PROTOTYPES = {
    "rg_policy_load": (_c_int, [_cp, _vp, _pvp, _cp, _c_size_t]),
    "rg_policy_baseline": (_c_int, [_vp, _cp, _pvp, _cp, _c_size_t]),
    "rg_policy_free": (None, [_vp]),
    "rg_policy_kind": (_cp, [_vp]),
    "rg_policy_model": (_vp, [_vp]),
    "rg_policy_act": (_c_int32, [_vp, _vp, _c_uint64, _c_int32]),
    "rg_eval_seed": (_c_uint64, [_c_uint64, _c_int64]),
    "rg_evaluate": (_c_int, [_vp, _vp, _c_int, _c_uint64, _c_int, ctypes.POINTER(EvalStats), _vp]),
}

_lock = threading.Lock()
_lib = None
_path = None
_has_agents = False


def _candidates():
    """Yields (path, explicit) in search order."""
    here = os.path.dirname(os.path.abspath(__file__))
    for name in ("librocketgym.so", "librocketgym.so.0"):
        yield os.path.join(here, name), False
    yield os.path.normpath(os.path.join(here, os.pardir, os.pardir, "build", "lib", "librocketgym.so")), False


def _open():
    env = os.environ.get("ROCKETGYM_LIBRARY")
    if env:
        try:
            return ctypes.CDLL(env), env
        except OSError as e:
            raise LibraryError(f"rocketgym: ROCKETGYM_LIBRARY={env!r} could not be loaded: {e}") from None
    tried = []
    for path, _ in _candidates():
        if os.path.exists(path):
            try:
                return ctypes.CDLL(path), path
            except OSError as e:
                tried.append(f"{path} ({e})")
        else:
            tried.append(path)
    try:
        return ctypes.CDLL("librocketgym.so.0"), "librocketgym.so.0"
    except OSError:
        tried.append("librocketgym.so.0 (system loader)")
    raise LibraryError(
        "rocketgym: cannot find the shared library librocketgym.so. Build it (cmake -S . -B build && "
        "cmake --build build) or set ROCKETGYM_LIBRARY to its path. Tried: " + ", ".join(tried)
    )


def _declare(lib, table):
    for name, (restype, argtypes) in table.items():
        f = getattr(lib, name)
        f.restype = restype
        f.argtypes = argtypes


def get():
    """Returns the loaded, declared, version-checked library (a ctypes.CDLL)."""
    global _lib, _path, _has_agents
    if _lib is not None:
        return _lib
    with _lock:
        if _lib is not None:
            return _lib
        lib, path = _open()
        try:
            lib.rg_version.restype = _cp
            lib.rg_version.argtypes = []
            version = lib.rg_version().decode()
        except AttributeError:
            raise LibraryError(f"rocketgym: {path} is not the rocketgym library (no rg_version)") from None
        if version != __version__:
            raise LibraryError(
                f"rocketgym: the library {path} is version {version} but the Python package is version "
                f"{__version__}; rebuild the library from the same source tree or point ROCKETGYM_LIBRARY "
                f"at a matching librocketgym.so"
            )
        try:
            _declare(lib, _PROTOTYPES)
        except AttributeError as e:
            raise LibraryError(f"rocketgym: {path} lacks a required function: {e}") from None
        try:
            _declare(lib, _AGENT_PROTOTYPES)
            _has_agents = True
        except AttributeError:
            _has_agents = False
        _path = path
        _lib = lib
        return lib


def library_path():
    """Returns the path of the loaded library (loading it if need be)."""
    get()
    return _path


def library_version():
    """Returns the loaded library's version string, "MAJOR.MINOR.PATCH"."""
    return get().rg_version().decode()


def has_agents():
    """Returns True when the library has the agents API (rg_policy_load, rg_evaluate, ...)."""
    get()
    return _has_agents


def strerror(code):
    return get().rg_strerror(int(code)).decode()


def message(err, code, what=None):
    """The message for a failed call: the library's text in err, else rg_strerror(code)."""
    text = err.value.decode(errors="replace") if err is not None else ""
    if not text:
        text = strerror(code)
        if what:
            text = f"{what}: {text}"
    return text


def errbuf():
    return ctypes.create_string_buffer(ERRLEN)


def check(code, err=None, what=None, cls=RocketGymError):
    if code < 0:
        raise cls(message(err, code, what), code)
    return code
