# uvms_integrators: advance the plant over one sample with the input held. Knows no controller.
# SUNDIALS stays an implementation detail (PRIVATE): no public header includes it.
file(GLOB UVMS_INTEGRATOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(uvms_integrators ${UVMS_INTEGRATOR_SOURCES})
target_link_libraries(uvms_integrators PUBLIC uvms_plant
  PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
  SUNDIALS::sunlinsoldense_shared)
