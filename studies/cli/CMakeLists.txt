# uvms_cli: the commands of `uvmsbench`, one file each: each parses its arguments and calls the
# libraries (a campaign, studies/scaleout/campaign.h; a tuning, studies/tuning/tune_campaign.h).
# The program is main.cc on top of it.
add_library(uvms_cli list_command.cc model_command.cc
  simulate_command.cc run_command.cc bounds_command.cc tune_command.cc version.cc)
target_link_libraries(uvms_cli PUBLIC uvms_tuning uvms_scaleout)
# The commit `uvmsbench --version` prints, rewritten at every build when it changed.
set(uvms_version_header ${CMAKE_CURRENT_BINARY_DIR}/generated/uvms_git_commit.h)
add_custom_target(uvms_version_header
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${UVMS_SOURCE_ROOT} -DOUT=${uvms_version_header}
    -P ${UVMS_SOURCE_ROOT}/cmake/write_version.cmake
  BYPRODUCTS ${uvms_version_header}
  COMMENT "uvmsbench: the commit for --version")
add_dependencies(uvms_cli uvms_version_header)
target_include_directories(uvms_cli PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# --version's build line; the provenance of a table has its own (studies/scaleout/CMakeLists.txt).
set_source_files_properties(version.cc PROPERTIES COMPILE_DEFINITIONS
  "UVMS_VERSION=\"${PROJECT_VERSION}\";UVMS_COMPILER=\"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\";UVMS_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\"")

add_executable(uvmsbench main.cc)
target_link_libraries(uvmsbench PRIVATE uvms_cli)
# Where the README, the scripts and the tests have always found it: build/studies/uvmsbench.
set_target_properties(uvmsbench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/studies)
uvms_install_library(uvms_cli cli)
uvms_install_headers()
install(TARGETS uvmsbench EXPORT uvmsbenchTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
