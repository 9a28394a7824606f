# Under RG_MPI: every --mpi tool under mpirun -n 2 and -n 3 equals one process, byte for byte
# (train: both agents, with periodic evaluations sharded over the ranks; and a killed run resumed
# under mpirun); ranks that disagree stop.
if(RG_MPI)
  foreach(what train-linear train-tabular train-resume evaluate sensitivity)
    string(REPLACE "-" "_" name "mpi_${what}_matches_one_process")
    add_test(NAME ${name}
             COMMAND bash ${PROJECT_SOURCE_DIR}/tests/mpi/compare.sh $<TARGET_FILE_DIR:train> ${what})
    set_tests_properties(${name} PROPERTIES LABELS mpi TIMEOUT 300 FAIL_REGULAR_EXPRESSION "FAIL:")
  endforeach()
  # Ranks given different arguments or input files stop at once, exit 2, writing nothing.
  add_test(NAME mpi_ranks_given_different_arguments_or_files_exit_2_naming_the_option_and_write_nothing
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/mpi/disagree.sh $<TARGET_FILE_DIR:train>)
  set_tests_properties(mpi_ranks_given_different_arguments_or_files_exit_2_naming_the_option_and_write_nothing
                       PROPERTIES LABELS mpi TIMEOUT 300 FAIL_REGULAR_EXPRESSION "FAIL:")
endif()
