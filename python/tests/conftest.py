"""Shared fixtures. The tests run against the INSTALLED package (``pip install .``): nothing here
puts the source tree on sys.path, and no environment variable is needed. Data files of the
repository (configs, examples) are found relative to this file."""

import os

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def takeoff_json():
    return os.path.join(ROOT, "configs", "takeoff.json")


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
