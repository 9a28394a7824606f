# The layering rule of cmake/layers.cmake (tests/layering/check.sh): every #include of the tree
# against the table, and the calls between the files of the libraries and of the tools' shared
# helpers (apps/), which must go one way.
set(_rg_rules "")
foreach(layer IN LISTS RG_LAYERS)
  string(REPLACE ";" "," _seen "${RG_SEES_${layer}}")
  list(APPEND _rg_rules "${layer}=${_seen}")
endforeach()
add_test(NAME includes_follow_the_layering_rule_without_cycles_or_repeated_file_names
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layering/check.sh includes ${PROJECT_SOURCE_DIR} ${_rg_rules})
set(_rg_objs rg_util rg_env_objects rg_agents_objects rg_analysis_objects rg_cli rg_formats rg_video)
if(TARGET rg_render_objects)
  list(APPEND _rg_objs rg_render_objects)
endif()
set(_rg_obj_files "")
foreach(o IN LISTS _rg_objs)
  list(APPEND _rg_obj_files $<TARGET_OBJECTS:${o}>)
endforeach()
add_test(NAME no_two_library_files_call_each_other_in_a_circle
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layering/check.sh calls ${_rg_obj_files} COMMAND_EXPAND_LISTS)
add_test(NAME layering_checks_report_a_forbidden_include_an_include_cycle_a_repeated_name_and_a_call_circle
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layering/check.sh selftest)
set_tests_properties(includes_follow_the_layering_rule_without_cycles_or_repeated_file_names
                     no_two_library_files_call_each_other_in_a_circle
                     layering_checks_report_a_forbidden_include_an_include_cycle_a_repeated_name_and_a_call_circle
                     PROPERTIES LABELS c FAIL_REGULAR_EXPRESSION "FAIL:")
set_tests_properties(layering_checks_report_a_forbidden_include_an_include_cycle_a_repeated_name_and_a_call_circle
                     PROPERTIES ENVIRONMENT "CC=${CMAKE_C_COMPILER}")
