# Faults inside trials, end to end: each kind of fault (divergence, a solver failure, a
# controller exception, a non-finite torque) ends its trial as a failed row with the reason while
# the campaign goes on, and a plugin the loader must refuse stops the program before any work
# (exit 2, one line). The misbehaving plugins are built in tests/plugins/.
# The same controller faults in process, on the trial loop itself, with laws linked in.
math(EXPR uvms_faults_timeout "120 * ${UVMS_TEST_TIMEOUT_SCALE}")
uvms_add_test(faults_trial_test SOURCES trial_faults_test.cc LIBS uvms_simulation)

set(UVMS_FAULTS_TEST ${CMAKE_CURRENT_SOURCE_DIR}/faults_test.py)
set(UVMS_FAULTS_ARGUMENTS
  --binary $<TARGET_FILE:uvmsbench>
  --source ${UVMS_SOURCE_ROOT}
  --plugin throw=$<TARGET_FILE:uvms_fault_throw_plugin>
  --plugin nan=$<TARGET_FILE:uvms_fault_nan_plugin>
  --plugin wrong_abi=$<TARGET_FILE:uvms_fault_wrong_abi_plugin>
  --plugin taken_name=$<TARGET_FILE:uvms_fault_taken_name_plugin>
  --plugin throwing_registration=$<TARGET_FILE:uvms_fault_throwing_registration_plugin>)

foreach(case divergence solver_failure euler_singularity plugin_controller_exception
    plugin_non_std_exception plugin_constructor_exception non_finite_torque
    plugin_throws_every_step plugin_refused plugin_refusal_says_what_was_expected
    deep_json_inputs)
  add_test(NAME faults.${case}
    COMMAND /usr/bin/python3 ${UVMS_FAULTS_TEST} ${UVMS_FAULTS_ARGUMENTS} --case ${case})
  set_tests_properties(faults.${case} PROPERTIES TIMEOUT ${uvms_faults_timeout})
endforeach()
if(UVMS_WITH_MPI)
  add_test(NAME faults.plugin_throws_every_step_mpi_two_ranks
    COMMAND /usr/bin/python3 ${UVMS_FAULTS_TEST} ${UVMS_FAULTS_ARGUMENTS}
      --mpiexec ${MPIEXEC_EXECUTABLE} --case plugin_throws_every_step_mpi)
  set_tests_properties(faults.plugin_throws_every_step_mpi_two_ranks PROPERTIES
    TIMEOUT ${uvms_faults_timeout} LABELS mpi)
endif()
