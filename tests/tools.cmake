# The tools' shared layer (apps/cli_opts.c, apps/cli_signal.c), each tool run as a process:
# stdout on a full device, signals while writing, and their --help against the docs' tables.
rg_cmocka(test_tool_faults SOURCES test_tool_faults.c TESTS
  every_tool_exits_1_naming_standard_output_when_it_is_full
  simulate_killed_while_writing_leaves_no_temporary_file
  evaluate_killed_while_writing_its_video_leaves_no_temporary_file
  sensitivity_killed_leaves_neither_temporary_files_nor_its_directory
  train_stopped_by_sigint_says_what_a_resume_continues_from_and_loses
  train_stopped_before_any_checkpoint_says_every_episode_is_lost
)
foreach(_rg_tool simulate train evaluate bench linearize sensitivity)
  add_dependencies(test_tool_faults ${_rg_tool})
endforeach()
set_tests_properties(train_stopped_by_sigint_says_what_a_resume_continues_from_and_loses
                     sensitivity_killed_leaves_neither_temporary_files_nor_its_directory PROPERTIES TIMEOUT 300)
rg_cmocka(test_tool_docs SOURCES test_tool_docs.c TESTS
  every_tool_help_lists_the_options_of_its_docs_table
)
foreach(_rg_tool simulate train evaluate bench linearize sensitivity)
  add_dependencies(test_tool_docs ${_rg_tool})
endforeach()
