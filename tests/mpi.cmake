# Under RG_MPI: every --mpi tool under mpirun -n 2 and -n 3 equals one process, byte for byte.
if(RG_MPI)
  foreach(tool train evaluate sensitivity)
    add_test(NAME mpi_${tool}_matches_one_process
             COMMAND bash ${PROJECT_SOURCE_DIR}/tests/mpi/compare.sh $<TARGET_FILE_DIR:train> ${tool})
    set_tests_properties(mpi_${tool}_matches_one_process PROPERTIES LABELS mpi TIMEOUT 300
                         FAIL_REGULAR_EXPRESSION "FAIL:")
  endforeach()
endif()
