# The project's own targets, collected after every add_subdirectory, for the settings and the
# target lists that apply to all of them (uvms_tests).

# Every target of `directory` and below, depth first.
function(uvms_collect_targets directory out)
  get_property(targets DIRECTORY ${directory} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirectories DIRECTORY ${directory} PROPERTY SUBDIRECTORIES)
  foreach(sub ${subdirectories})
    uvms_collect_targets(${sub} sub_targets)
    list(APPEND targets ${sub_targets})
  endforeach()
  set(${out} ${targets} PARENT_SCOPE)
endfunction()

# uvms_tests: everything the test suite runs, which is every target but the benchmark programs
# and the measurement programs (property UVMS_MEASUREMENT_PROGRAM): timing and measuring
# programs, not tests (the libraries of benchmarks/ that tests link come in as their
# dependencies). scripts/test.sh builds it; `cmake --build build` builds all.
function(uvms_add_tests_target)
  add_custom_target(uvms_tests)
  foreach(target ${UVMS_ALL_TARGETS})
    get_target_property(type ${target} TYPE)
    get_target_property(folder ${target} SOURCE_DIR)
    get_target_property(measurement ${target} UVMS_MEASUREMENT_PROGRAM)
    if(type STREQUAL "EXECUTABLE" AND
       (folder STREQUAL "${PROJECT_SOURCE_DIR}/benchmarks" OR measurement))
      continue()
    endif()
    if(type MATCHES "^(EXECUTABLE|STATIC_LIBRARY|OBJECT_LIBRARY|MODULE_LIBRARY|SHARED_LIBRARY)$"
       OR (type STREQUAL "UTILITY" AND NOT target STREQUAL "uvms_tests"))
      add_dependencies(uvms_tests ${target})
    endif()
  endforeach()
endfunction()
