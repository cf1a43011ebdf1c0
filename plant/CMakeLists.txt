# uvms_plant: parameters, kinematics, dynamics, hydrodynamics, restoring forces, currents.
# Knows nothing of SUNDIALS or of any controller.
add_library(uvms_plant kinematics.cc model_parameters.cc
  ocean_current.cc random.cc urdf_export.cc uvms_model.cc xi_form.cc)
target_sources(uvms_plant PRIVATE actuation.cc)  # thrusters and joint actuators (issue 12)
target_sources(uvms_plant PRIVATE waves.cc)  # JONSWAP irregular waves (issue 13)
# The model's algorithms, one per file (plant/uvms_model.h composes them; issue 28).
set(uvms_plant_algorithm_headers algorithm/cholesky.h algorithm/crba.h algorithm/energy.h
  algorithm/hydrodynamics.h algorithm/rnea.h algorithm/spatial.h algorithm/tree.h
  algorithm/tree_kinematics.h)
target_sources(uvms_plant PRIVATE algorithm/cholesky.cc algorithm/crba.cc algorithm/energy.cc
  algorithm/hydrodynamics.cc algorithm/rnea.cc algorithm/tree.cc algorithm/tree_kinematics.cc)
target_include_directories(uvms_plant PUBLIC $<BUILD_INTERFACE:${UVMS_SOURCE_ROOT}>
  $<INSTALL_INTERFACE:${UVMS_INSTALL_INCLUDEDIR}>)
target_compile_features(uvms_plant PUBLIC cxx_std_20)
target_link_libraries(uvms_plant PUBLIC uvms_common Eigen3::Eigen nlohmann_json::nlohmann_json)
# The source tree, for the tests and the last place the data is looked for
# (studies/simulation/study.h, DataDirectories): a build-tree path, so never exported.
target_compile_definitions(uvms_plant PUBLIC
  $<BUILD_INTERFACE:UVMS_SOURCE_DIR="${UVMS_SOURCE_ROOT}">)
if(UVMS_CHECK_NO_MALLOC)
  # The top CMakeLists defines it for the whole tree; code built against the install (a plugin)
  # gets it from here, so that it compiles Eigen as the libraries it links were compiled.
  target_compile_definitions(uvms_plant INTERFACE $<INSTALL_INTERFACE:EIGEN_RUNTIME_NO_MALLOC>)
endif()
uvms_install_library(uvms_plant plant)
uvms_install_headers()
# uvms_model.h includes algorithm/tree.h: the folder's headers go with it.
install(FILES ${uvms_plant_algorithm_headers} DESTINATION ${UVMS_INSTALL_INCLUDEDIR}/plant/algorithm)
