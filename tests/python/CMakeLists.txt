# The Python package's tests (python/, docs/python.md), one CTest test per pytest file, run by
# Debian's python3-pytest on the package in the build tree.
foreach(suite model controllers run env readme interrupt)
  add_test(NAME python.${suite}
    COMMAND ${UVMS_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
      ${CMAKE_CURRENT_SOURCE_DIR}/test_${suite}.py)
  set_tests_properties(python.${suite} PROPERTIES
    LABELS python
    TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${UVMS_PYTHON_PACKAGE_DIR};UVMSBENCH_CLI=$<TARGET_FILE:uvmsbench>;UVMS_SOURCE_DIR=${UVMS_SOURCE_ROOT}")
endforeach()
# It times how fast a run stops after SIGINT (< 2 s) on both cores: never beside another test.
set_tests_properties(python.interrupt PROPERTIES RUN_SERIAL TRUE)
