# uvms_integrators: advance the plant over one sample with the input held. Knows no controller.
file(GLOB UVMS_INTEGRATOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(NOT UVMS_INTEGRATOR_SOURCES)
  return()  # folder not populated yet
endif()
add_library(uvms_integrators ${UVMS_INTEGRATOR_SOURCES})
target_link_libraries(uvms_integrators PUBLIC uvms_plant
  SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
  SUNDIALS::sunlinsoldense_shared)
