# The trial loop, the Monte Carlo runner and the command line, tested end to end.
uvms_add_test(trial_test SOURCES trial_test.cc LIBS uvms_cli uvms_test_support)

set(UVMS_PYTHON /usr/bin/python3)
set(UVMS_CLI_TEST ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.py)
foreach(case model_command bad_input simulate_trace run_determinism replay failed_trial plugin
    published_reproduces)
  add_test(NAME cli.${case}
    COMMAND ${UVMS_PYTHON} ${UVMS_CLI_TEST} --binary $<TARGET_FILE:uvmsbench>
      --source ${UVMS_SOURCE_ROOT} --case ${case}
      --plugin $<$<TARGET_EXISTS:uvms_example_controller_plugin>:$<TARGET_FILE:uvms_example_controller_plugin>>)
  set_tests_properties(cli.${case} PROPERTIES TIMEOUT 300)
endforeach()
if(UVMS_WITH_MPI)
  add_test(NAME cli.run_mpi_two_ranks
    COMMAND ${UVMS_PYTHON} ${UVMS_CLI_TEST} --binary $<TARGET_FILE:uvmsbench>
      --source ${UVMS_SOURCE_ROOT} --case run_mpi --mpiexec ${MPIEXEC_EXECUTABLE})
  set_tests_properties(cli.run_mpi_two_ranks PROPERTIES TIMEOUT 300)
  add_test(NAME cli.tune_mpi_two_ranks
    COMMAND ${UVMS_PYTHON} ${UVMS_CLI_TEST} --binary $<TARGET_FILE:uvmsbench>
      --source ${UVMS_SOURCE_ROOT} --case tune_mpi --mpiexec ${MPIEXEC_EXECUTABLE})
  set_tests_properties(cli.tune_mpi_two_ranks PROPERTIES TIMEOUT 300)
endif()
