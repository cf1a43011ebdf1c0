# The JSON Schemas of the input files (schemas/*.schema.json, docs/study_files.md "Schemas"):
# every shipped study, tune and model file validates against its schema (python3-jsonschema),
# and the drift test holds each schema against the parsers' own key tables, both ways, through
# schema_probe (a JsonReaderObserver recording every object the parsers accept).
set(UVMS_PYTHON /usr/bin/python3)

add_executable(schema_probe schema_probe.cc)
target_link_libraries(schema_probe PRIVATE uvms_tuning)
target_include_directories(schema_probe PRIVATE ${UVMS_SOURCE_ROOT})

add_test(NAME schemas.shipped_files_validate
  COMMAND ${UVMS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_schemas.py validate
          --source ${UVMS_SOURCE_ROOT})
add_test(NAME schemas.match_parsers
  COMMAND ${UVMS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_schemas.py drift
          --source ${UVMS_SOURCE_ROOT} --probe $<TARGET_FILE:schema_probe>)
add_test(NAME schemas.drift_test_fails_on_drift
  COMMAND ${UVMS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_schemas.py self-test
          --source ${UVMS_SOURCE_ROOT} --probe $<TARGET_FILE:schema_probe>)
set_tests_properties(schemas.shipped_files_validate schemas.match_parsers
  schemas.drift_test_fails_on_drift PROPERTIES LABELS schemas TIMEOUT 60)
