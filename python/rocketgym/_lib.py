"""Loads the extension module rocketgym._core, and through it the shared library.

The package ships ``_core`` (the CPython extension) and ``librocketgym.so.1`` side by side; the
extension finds the library through its RPATH. Setting the environment variable
``ROCKETGYM_LIBRARY`` to the path of another ``librocketgym.so`` (a debug or sanitizer build, say)
loads that one first, and the extension then uses it (the dynamic loader matches it by its
SONAME). Either way the library's ``rg_version()`` must equal the version the extension was
built from, else ``import rocketgym`` raises LibraryError.
"""

import ctypes
import os

from ._errors import LibraryError

_override = os.environ.get("ROCKETGYM_LIBRARY")
if _override:
    try:
        ctypes.CDLL(_override, mode=os.RTLD_NOW | os.RTLD_GLOBAL)
    except OSError as e:
        raise LibraryError(f"rocketgym: ROCKETGYM_LIBRARY={_override!r} could not be loaded: {e}") from None

try:
    from . import _core
except ImportError as e:
    raise LibraryError(
        f"rocketgym: the extension module rocketgym._core could not be loaded ({e}); install the package with "
        f"`python3 -m pip install .` from the source tree"
    ) from None


def library_path():
    """Returns the path of the loaded librocketgym shared library."""
    with open("/proc/self/maps") as f:
        for line in f:
            path = line.split(None, 5)[-1].strip()
            if os.path.basename(path).startswith("librocketgym.so"):
                return path
    return None


def library_version():
    """Returns the loaded library's version string, "MAJOR.MINOR.PATCH"."""
    return _core.version()


if _core.version() != _core.VERSION:
    raise LibraryError(
        f"rocketgym: the library {library_path()} is version {_core.version()} but the extension was built from "
        f"version {_core.VERSION}; point ROCKETGYM_LIBRARY at a matching librocketgym.so"
    )
