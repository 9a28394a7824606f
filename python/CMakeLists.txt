# The Python package's tests (pytest over ctypes bindings of the shared library), one CTest test.
# Runs the system interpreter (Debian's python3-numpy, python3-pytest, python3-matplotlib):
# override with -DRG_PYTHON=/path/to/python3.
set(RG_PYTHON /usr/bin/python3 CACHE FILEPATH "Python interpreter for the Python package's tests")

if(DEFINED RG_PYTHON_TESTS AND NOT RG_PYTHON_TESTS)
  return()
endif()

execute_process(COMMAND ${RG_PYTHON} -c "import numpy, pytest, matplotlib"
                RESULT_VARIABLE _rg_py_ok OUTPUT_QUIET ERROR_QUIET)
if(NOT _rg_py_ok EQUAL 0)
  message(WARNING "rocketgym: ${RG_PYTHON} lacks numpy, pytest or matplotlib; the Python tests are not registered "
                  "(apt-get install python3-numpy python3-pytest python3-matplotlib)")
  return()
endif()

add_test(NAME python_tests
         COMMAND ${RG_PYTHON} -m pytest -q -p no:cacheprovider python/tests
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/..)
set_tests_properties(python_tests PROPERTIES
  ENVIRONMENT "ROCKETGYM_LIBRARY=$<TARGET_FILE:rocketgym>;PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1;ROCKETGYM_REQUIRE_TESTS=1;MPLBACKEND=Agg"
  # pytest exits non-zero when a test fails or none was collected; the conftest hook fails a run
  # in which none passed; this catches a runner that printed the same.
  FAIL_REGULAR_EXPRESSION "no tests ran|no test ran"
  LABELS python
  TIMEOUT 300)
