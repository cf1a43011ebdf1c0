# uvms_simulation: study files and the sampled-data trial loop, composing the plant, a
# controller and an integrator.
add_library(uvms_simulation study.cc trial.cc interrupt.cc)
target_link_libraries(uvms_simulation PUBLIC uvms_reference uvms_analysis uvms_controllers
  uvms_integrators)
