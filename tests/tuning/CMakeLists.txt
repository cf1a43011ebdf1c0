# Suites for the NLopt gain tuner (studies/tuning.h): the optimiser core on problems with a known
# optimum, the search space and the tune file's refusals, the tuning of one controller through an
# injected trial runner and through the plant, and the command line's exit codes.
uvms_add_test(tuning_test
  SOURCES optimizer_test.cc search_space_test.cc tune_controller_test.cc tune_command_test.cc
  LIBS uvms_cli)
# The command-line cases run the real program, so that exit code 2 is what a user sees.
add_dependencies(tuning_test uvmsbench)
target_compile_definitions(tuning_test PRIVATE UVMSBENCH_PATH="$<TARGET_FILE:uvmsbench>")
