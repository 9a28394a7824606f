# The installable library: what the shared libraries export, the public headers from C++, and
# consumers built out of tree against an installed (and then moved) prefix.
foreach(lib IN LISTS RG_LIBRARIES)
  add_test(NAME ${lib}_exports_exactly_the_committed_symbol_list
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/abi/check_symbols.sh $<TARGET_FILE:${lib}>
                   ${CMAKE_CURRENT_SOURCE_DIR}/abi/lib${lib}.symbols)
  set_tests_properties(${lib}_exports_exactly_the_committed_symbol_list PROPERTIES LABELS c)
endforeach()

# Consumers (tests/consumer/run.sh): each installs this build into a temporary prefix, moves it,
# and builds against it. Label "install" (not matched by the sanitizer run's `ctest -L c`).
include(CheckLanguage)
check_language(CXX)
if(NOT CMAKE_CXX_COMPILER)
  message(FATAL_ERROR "rocketgym: the consumer tests need a C++ compiler (apt-get install g++)")
endif()
foreach(check relocatable headers cmake pkgconfig versions)
  set(_t consumer_${check})
  add_test(NAME ${_t} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR}
                              ${PROJECT_SOURCE_DIR} ${CMAKE_C_COMPILER} ${CMAKE_CXX_COMPILER} ${check})
  set_tests_properties(${_t} PROPERTIES LABELS install TIMEOUT 300 FAIL_REGULAR_EXPRESSION "FAIL:")
endforeach()
set_tests_properties(consumer_relocatable PROPERTIES
                     PASS_REGULAR_EXPRESSION "ok: installed files are relative to the prefix")
set_tests_properties(consumer_headers PROPERTIES PASS_REGULAR_EXPRESSION "ok: every public header")
set_tests_properties(consumer_cmake PROPERTIES PASS_REGULAR_EXPRESSION "ok: find_package")
set_tests_properties(consumer_pkgconfig PROPERTIES PASS_REGULAR_EXPRESSION "ok: cc with pkg-config")
set_tests_properties(consumer_versions PROPERTIES PASS_REGULAR_EXPRESSION "ok: the versions agree")

# A parent project holding rocketgym through add_subdirectory: the parent's flags win, the
# exact-math options stay, no warnings, output directories or tests leak (tests/nested/run.sh).
add_test(NAME nested_build_keeps_the_parents_flags_and_steps_an_episode
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/nested/run.sh ${PROJECT_SOURCE_DIR} ${CMAKE_C_COMPILER})
set_tests_properties(nested_build_keeps_the_parents_flags_and_steps_an_episode PROPERTIES
                     LABELS build TIMEOUT 600 FAIL_REGULAR_EXPRESSION "FAIL:" PASS_REGULAR_EXPRESSION "ok: rocketgym nests")
