# Bad input at tool level: one table of cases (tests/test_bad_input.c) over every tool, the
# config error table in every tool, and numerical faults (non-finite state, gimbal lock).
rg_cmocka(test_bad_input SOURCES test_bad_input.c TESTS
  bad_input_simulate
  bad_input_train
  bad_input_evaluate
  bad_input_bench
  bad_input_linearize
  bad_input_sensitivity
  config_error_table_fails_cleanly_in_every_tool
  env_nonfinite_state_ends_the_episode_with_failure_nonfinite
  env_huge_finite_state_gives_finite_observations_and_rewards
  simulate_nonfinite_flight_reports_the_event_without_inf_or_nan
  simulate_infinite_acceleration_prints_no_inf
  simulate_gimbal_lock_is_reported_without_inf_or_nan
  json_outputs_parse_strictly_when_numbers_overflow
  sensitivity_write_failure_names_the_reason_and_leaves_no_file
  json_reading_memory_is_a_bounded_multiple_of_the_file_size
  json_allocation_failure_is_out_of_memory_not_malformed_json
)
# The tests run the tools themselves (linearize and sensitivity when they are built).
foreach(_rg_tool simulate train evaluate bench linearize sensitivity)
  if(TARGET ${_rg_tool})
    add_dependencies(test_bad_input ${_rg_tool})
  endif()
endforeach()
set_tests_properties(bad_input_simulate bad_input_train bad_input_evaluate PROPERTIES TIMEOUT 300)
