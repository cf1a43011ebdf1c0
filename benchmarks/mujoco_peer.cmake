# uvms_mujoco_peer: the rigid UVMS in MuJoCo, loaded from our URDF export. Used by the peer
# benchmarks and by the MuJoCo cross-check test, so it is defined here and included from both
# (the tests may be built without the benchmarks).
if(UVMS_WITH_MUJOCO AND NOT TARGET uvms_mujoco_peer)
  # Debian's libmujoco-dev 2.2.2 exports /usr/include/libqhull_r/ as an include directory of
  # mujoco::mujoco although MuJoCo's public headers never include qhull and no installed package
  # needs to provide it; CMake refuses a non-existent path, so keep only the ones that exist.
  get_target_property(_uvms_mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
  set(_uvms_mujoco_existing)
  foreach(dir ${_uvms_mujoco_includes})
    if(EXISTS ${dir})
      list(APPEND _uvms_mujoco_existing ${dir})
    endif()
  endforeach()
  set_target_properties(mujoco::mujoco PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${_uvms_mujoco_existing}")

  add_library(uvms_mujoco_peer STATIC ${UVMS_SOURCE_ROOT}/benchmarks/mujoco_peer.cc)
  target_include_directories(uvms_mujoco_peer PUBLIC ${UVMS_SOURCE_ROOT})
  target_link_libraries(uvms_mujoco_peer PUBLIC uvms_plant mujoco::mujoco)
endif()

# uvms_mujoco_trial: whole trials of a study on MuJoCo's rigid tree, driven by our controllers
# (mujoco_trial.h), for the trial peer benchmark, the rigid work-precision diagram and their test.
if(UVMS_WITH_MUJOCO AND NOT TARGET uvms_mujoco_trial)
  add_library(uvms_mujoco_trial STATIC ${UVMS_SOURCE_ROOT}/benchmarks/mujoco_trial.cc)
  target_link_libraries(uvms_mujoco_trial PUBLIC uvms_mujoco_peer uvms_simulation)
endif()
