# uvms_studies: trajectories, the sampled-data trial loop, metrics, Monte Carlo, tuning, result
# tables. Composes the plant, the controllers and the integrators. The program `uvmsbench` is
# studies/main.cc on top of it.
file(GLOB UVMS_STUDY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER UVMS_STUDY_SOURCES EXCLUDE REGEX ".*/main\\.cc$")
add_library(uvms_studies ${UVMS_STUDY_SOURCES})
target_link_libraries(uvms_studies PUBLIC uvms_plant NLopt::nlopt Threads::Threads)
foreach(layer uvms_controllers uvms_integrators)
  if(TARGET ${layer})
    target_link_libraries(uvms_studies PUBLIC ${layer})
  endif()
endforeach()
if(UVMS_WITH_MPI)
  target_link_libraries(uvms_studies PUBLIC MPI::MPI_C)
  target_compile_definitions(uvms_studies PUBLIC UVMS_WITH_MPI=1)
endif()
target_compile_definitions(uvms_studies PRIVATE
  UVMS_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
  UVMS_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  UVMS_CXX_FLAGS="${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_RELEASE}")

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
  add_executable(uvmsbench main.cc)
  target_link_libraries(uvmsbench PRIVATE uvms_studies)
endif()
