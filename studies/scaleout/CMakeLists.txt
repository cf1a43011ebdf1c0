# uvms_scaleout: trials spread over threads and MPI ranks, Monte Carlo result tables, the
# disturbance bounds of a study.
add_library(uvms_scaleout parallel.cc checkpoint.cc monte_carlo.cc bounds.cc)
target_link_libraries(uvms_scaleout PUBLIC uvms_simulation Threads::Threads)
if(UVMS_WITH_MPI)
  target_link_libraries(uvms_scaleout PUBLIC MPI::MPI_C)
  target_compile_definitions(uvms_scaleout PUBLIC UVMS_WITH_MPI=1)
endif()
uvms_install_library(uvms_scaleout scaleout)
uvms_install_headers()
