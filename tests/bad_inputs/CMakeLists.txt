# The bad-input corpus (issue 11): every cases/*.case file is one CTest test, bad_input.NAME,
# run by run_bad_inputs.py (the file format is in its docstring). A new case file is picked up
# at the next configure.
set(UVMS_BAD_INPUT_RUNNER ${CMAKE_CURRENT_SOURCE_DIR}/run_bad_inputs.py)
file(GLOB UVMS_BAD_INPUT_CASES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cases/*.case)
foreach(case_file ${UVMS_BAD_INPUT_CASES})
  get_filename_component(case_name ${case_file} NAME_WE)
  add_test(NAME bad_input.${case_name}
    COMMAND /usr/bin/python3 ${UVMS_BAD_INPUT_RUNNER} --binary $<TARGET_FILE:uvmsbench>
      --source ${UVMS_SOURCE_ROOT}
      --plugin=$<$<TARGET_EXISTS:uvms_example_controller_plugin>:$<TARGET_FILE:uvms_example_controller_plugin>>
      ${case_file})
  # Every case is refused before any work, or (the positive ones) runs a 1 s trial. A case that
  # needs the example plugin is skipped (77) in a build without it.
  set_tests_properties(bad_input.${case_name} PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
endforeach()
