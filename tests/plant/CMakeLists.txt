# Plant tests: one GoogleTest binary per *_test.cc (plant_<file>), so that a suite builds, runs
# and fails on its own. Shared helpers live in plant_testing.h.
include(${UVMS_SOURCE_ROOT}/benchmarks/mujoco_peer.cmake)

foreach(stem dynamics_test hydrodynamics_test input_keys_test json_reader_test kinematics_test
    bluerov2_heavy_test
    model_parameters_test mujoco_test no_allocation_test stability_test xi_form_test)
  set(source ${stem}.cc)
  set(libs uvms_plant uvms_test_support)
  if(stem STREQUAL "mujoco_test")
    # The rigid part against MuJoCo, loaded from our URDF export.
    if(NOT UVMS_WITH_MUJOCO)
      continue()
    endif()
    list(APPEND libs uvms_mujoco_peer)
  endif()
  uvms_add_test(plant_${stem} SOURCES ${source} LIBS ${libs})
endforeach()
# Allocation, actuator dynamics and limits; NLopt is the independent minimiser of the bounded
# allocation's optimality check.
uvms_add_test(plant_actuation_test SOURCES actuation_test.cc
  LIBS uvms_plant uvms_test_support NLopt::nlopt)
# The arm in water (strip theory) and the Froude-Krylov force (issue 13).
foreach(stem arm_hydrodynamics_test froude_krylov_test)
  uvms_add_test(plant_${stem} SOURCES ${stem}.cc LIBS uvms_plant uvms_test_support)
endforeach()
# Irregular waves: spectrum, kinematics, reproducibility and input errors (issue 13).
uvms_add_test(plant_waves_test SOURCES waves_test.cc LIBS uvms_plant uvms_test_support)
uvms_add_test(plant_vector_math_test SOURCES vector_math_test.cc LIBS uvms_plant)
# The field tables of plant/parameter_fields.h (waves and ocean current keys; issue 28).
uvms_add_test(plant_parameter_fields_test SOURCES parameter_fields_test.cc LIBS uvms_plant)
# The second-order current (plant/ocean_current.h with acceleration_time_constant_s > 0).
uvms_add_test(plant_ocean_current_acceleration_test SOURCES ocean_current_acceleration_test.cc
  LIBS uvms_plant uvms_test_support)
