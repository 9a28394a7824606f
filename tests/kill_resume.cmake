# Durability: train killed with SIGKILL at fixed-seed random points, resumed, ends byte-identical
# to an uninterrupted run; a resume removes stale temporary files; a progress.csv removed under
# a run stops it.
rg_cmocka(test_kill_resume SOURCES test_kill_resume.c TESTS
  train_survives_four_sigkills_and_resumes_bit_identical
  train_resume_removes_stale_temporary_files
  train_stops_when_progress_csv_is_removed_or_replaced_under_it
)
add_dependencies(test_kill_resume train)
set_tests_properties(train_survives_four_sigkills_and_resumes_bit_identical
                     train_resume_removes_stale_temporary_files PROPERTIES TIMEOUT 120)
