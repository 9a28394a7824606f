"""Shared fixtures. The package is imported from the source tree (python/); the library from
ROCKETGYM_LIBRARY or the package's own search (see rocketgym/_lib.py)."""

import os
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
PYDIR = os.path.dirname(HERE)
ROOT = os.path.dirname(PYDIR)
if PYDIR not in sys.path:
    sys.path.insert(0, PYDIR)

import rocketgym  # noqa: E402


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def lib_path():
    """The loaded library's path; a missing library fails the tests that need it."""
    return rocketgym.library_path()


@pytest.fixture(scope="session")
def bin_dir(lib_path):
    """The build tree's tool directory (<build>/bin) next to <build>/lib, or None."""
    d = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(lib_path))), "bin")
    return d if os.path.isdir(d) else None


@pytest.fixture(scope="session")
def takeoff_json(root):
    return os.path.join(root, "configs", "takeoff.json")


# With ROCKETGYM_REQUIRE_TESTS set (CTest sets it), a run in which no test passed fails, even
# when everything was skipped or deselected (pytest itself exits 5 only when nothing was collected).
_passed = 0


def pytest_runtest_logreport(report):
    global _passed
    if report.when == "call" and report.passed:
        _passed += 1


def pytest_sessionfinish(session, exitstatus):
    if os.environ.get("ROCKETGYM_REQUIRE_TESTS") and _passed == 0 and exitstatus == 0:
        session.exitstatus = pytest.ExitCode.TESTS_FAILED
        print("\nrocketgym: no test ran (ROCKETGYM_REQUIRE_TESTS is set)")
