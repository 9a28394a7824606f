"""The exceptions rocketgym raises. Every one derives from RocketGymError; those about bad input
(a config, an action, a policy file, a seed) also derive from ValueError."""

__all__ = [
    "RocketGymError",
    "ConfigError",
    "InvalidActionError",
    "InvalidArgumentError",
    "StateError",
    "LibraryError",
]

# Error codes of include/rocketgym/error.h.
RG_EINVAL = -1
RG_ENOMEM = -2
RG_EIO = -3
RG_EPARSE = -4
RG_ECONFIG = -5
RG_ERANGE = -6
RG_ELIMIT = -7
RG_ESTATE = -8
RG_EMISMATCH = -9
RG_EVERSION = -10
RG_ENUMERIC = -11
RG_ETHREAD = -12


class RocketGymError(Exception):
    """An error reported by the rocketgym library or its bindings.

    ``code`` is the library's negative error code (``RG_E*``), or None when the error arose in
    Python; ``str(e)`` is the library's message when it wrote one."""

    def __init__(self, message, code=None):
        super().__init__(message)
        self.code = code


class ConfigError(RocketGymError, ValueError):
    """A config (path, builtin name or dict) or a policy file could not be loaded or is invalid."""


class InvalidActionError(RocketGymError, ValueError):
    """An action is not an integer of the action space."""


class InvalidArgumentError(RocketGymError, ValueError):
    """An argument is invalid (a number of environments or threads, a seed, a shape)."""


class StateError(RocketGymError, RuntimeError):
    """A call came in the wrong order: step before reset, step after the episode ended, or use
    after close."""


class LibraryError(RocketGymError, OSError):
    """The shared library librocketgym.so could not be found or loaded, or its version differs
    from the package's."""
