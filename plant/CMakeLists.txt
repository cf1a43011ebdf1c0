# uvms_plant: parameters, kinematics, dynamics, hydrodynamics, restoring forces, currents.
# Knows nothing of SUNDIALS or of any controller.
file(GLOB UVMS_PLANT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(uvms_plant ${UVMS_PLANT_SOURCES})
target_include_directories(uvms_plant PUBLIC ${UVMS_SOURCE_ROOT})
target_link_libraries(uvms_plant PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_definitions(uvms_plant PUBLIC
  UVMS_SOURCE_DIR="${UVMS_SOURCE_ROOT}")
