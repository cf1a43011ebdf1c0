# Plant tests: one GoogleTest binary per *_test.cc (plant_<file>), so that a suite builds, runs
# and fails on its own. Shared helpers live in plant_testing.h.
include(${UVMS_SOURCE_ROOT}/benchmarks/mujoco_peer.cmake)

file(GLOB UVMS_PLANT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(source ${UVMS_PLANT_TEST_SOURCES})
  get_filename_component(stem ${source} NAME_WE)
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
