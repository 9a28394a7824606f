"""``rocketgym TOOL [ARGS...]`` (also ``python -m rocketgym TOOL ...``): runs one of the C tools
shipped in the package (rocketgym/bin: simulate, linearize, sensitivity, bench, train, evaluate),
the same executables a CMake build puts in bin/, with the same options, outputs and exit status.
The process becomes the tool (os.execv): nothing of Python stays between the tool and its caller."""

import os
import sys

BIN_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "bin")

# The exit status of a bad command line, as the tools' own (docs/exit-codes-and-limits.md).
USAGE_ERROR = 2


def tools():
    """The names of the tools this package ships, sorted (empty in a build without them)."""
    try:
        names = os.listdir(BIN_DIR)
    except FileNotFoundError:
        return []
    return sorted(n for n in names if os.access(os.path.join(BIN_DIR, n), os.X_OK))


def tool_path(name):
    """The path of tool ``name``; ValueError when the package has no such tool."""
    if name not in tools():
        raise ValueError(f"rocketgym: no tool {name!r} (the tools: {', '.join(tools()) or 'none in this build'})")
    return os.path.join(BIN_DIR, name)


def _usage():
    return ("usage: rocketgym TOOL [ARGS...]   (or python -m rocketgym TOOL [ARGS...])\n"
            f"Runs one of the package's C tools: {', '.join(tools()) or 'none in this build'}.\n"
            "`rocketgym TOOL --help` prints the tool's own options; --version the package's version.\n")


def main(argv=None):
    argv = sys.argv[1:] if argv is None else list(argv)
    if not argv or argv[0] in ("-h", "--help"):
        (sys.stdout if argv else sys.stderr).write(_usage())
        return 0 if argv else USAGE_ERROR
    if argv[0] == "--version":
        from ._lib import _core

        print(f"rocketgym {_core.VERSION}")
        return 0
    try:
        path = tool_path(argv[0])
    except ValueError as e:
        sys.stderr.write(f"{e}\n")
        return USAGE_ERROR
    sys.stdout.flush()
    sys.stderr.flush()
    os.execv(path, [argv[0], *argv[1:]])


if __name__ == "__main__":
    sys.exit(main())
