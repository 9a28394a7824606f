# C unit tests (cmocka), one CTest test per cmocka test, named for what it checks.
# rg_cmocka(EXE source... TESTS name...) builds EXE and registers each name.
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

# The helpers every test shares (tests/testutil.h), compiled once.
add_library(rg_testutil STATIC testutil.c)
target_include_directories(rg_testutil PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rg_testutil PUBLIC rocketgym_static PkgConfig::CMOCKA)
target_compile_definitions(rg_testutil PRIVATE RG_BIN_DIR="${CMAKE_BINARY_DIR}/bin")

function(rg_cmocka exe)
  cmake_parse_arguments(ARG "" "" "SOURCES;TESTS" ${ARGN})
  add_executable(${exe} ${ARG_SOURCES})
  target_include_directories(${exe} PRIVATE ${CMAKE_SOURCE_DIR}/env ${CMAKE_SOURCE_DIR}/tests)
  target_link_libraries(${exe} PRIVATE rg_testutil rocketgym_static PkgConfig::CMOCKA)
  target_compile_definitions(${exe} PRIVATE RG_SOURCE_DIR="${CMAKE_SOURCE_DIR}" RG_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  foreach(t IN LISTS ARG_TESTS)
    add_test(NAME ${t} COMMAND ${exe} ${t})
    set_tests_properties(${t} PROPERTIES LABELS c)
  endforeach()
endfunction()

# Each area keeps its own list in tests/<area>.cmake.
file(GLOB _rg_test_lists ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
list(SORT _rg_test_lists)
foreach(f IN LISTS _rg_test_lists)
  include(${f})
endforeach()
