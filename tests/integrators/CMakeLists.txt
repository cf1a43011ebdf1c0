# Suites for integrators/ and for the randomness and ocean current of plant/ (those two plant
# suites live here because they come with the simulation engine).
# One binary, integrators_tests (unity batches).
uvms_add_test(integrators_tests SOURCES random_test.cc ocean_current_test.cc integrators_test.cc
  LIBS uvms_integrators uvms_test_support)
# Random123's Philox (librandom123-dev, header-only) is the random test's oracle.
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)
target_include_directories(integrators_tests PRIVATE ${RANDOM123_INCLUDE_DIR})

# Not a test: the measurement behind the ZOH strategy default (docs/integrators.md).
add_executable(integrators_zoh_measurement zoh_measurement.cc)
target_link_libraries(integrators_zoh_measurement PRIVATE uvms_integrators)
target_include_directories(integrators_zoh_measurement PRIVATE ${UVMS_SOURCE_ROOT})
set_property(TARGET integrators_zoh_measurement PROPERTY UVMS_MEASUREMENT_PROGRAM TRUE)
