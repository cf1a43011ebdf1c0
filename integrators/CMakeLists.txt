# uvms_integrators: advance the plant over one sample with the input held. Knows no controller.
# SUNDIALS stays an implementation detail (PRIVATE): no public header includes it.
add_library(uvms_integrators cvode_integrator.cc plant_integrator.cc plant_ode.cc
  rk4_integrator.cc)
target_link_libraries(uvms_integrators PUBLIC uvms_plant
  PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
  SUNDIALS::sunlinsoldense_shared)
uvms_install_library(uvms_integrators integrators)
uvms_install_headers()
# Compiled on its own, outside the unity batches: CvodeIntegrator::Impl holds the file's
# anonymous-namespace SUNDIALS handles, which GCC flags (-Wsubobject-linkage) once the file is
# included into a batch rather than compiled as the main file.
set_source_files_properties(cvode_integrator.cc PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
