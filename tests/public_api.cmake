# The installable library: what the shared libraries export, the public headers from C++, and
# consumers built out of tree against an installed (and then moved) prefix.
foreach(lib IN LISTS RG_LIBRARIES)
  add_test(NAME ${lib}_exports_exactly_the_committed_symbol_list
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/abi/check_symbols.sh $<TARGET_FILE:${lib}>
                   ${CMAKE_CURRENT_SOURCE_DIR}/abi/lib${lib}.symbols)
  set_tests_properties(${lib}_exports_exactly_the_committed_symbol_list PROPERTIES LABELS c)
endforeach()
