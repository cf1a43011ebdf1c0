# The example controller plugin, a MODULE loaded with dlopen. It carries its own copy of
# uvms_controllers and uvms_plant (static, position-independent), with every symbol hidden but
# the two entry points, so that nothing in it interposes on the loading program's copy.
add_library(uvms_example_controller_plugin MODULE pd_gravity.cc)
target_link_libraries(uvms_example_controller_plugin PRIVATE uvms_controllers)
set_target_properties(uvms_example_controller_plugin PROPERTIES
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_link_options(uvms_example_controller_plugin PRIVATE "LINKER:--exclude-libs,ALL")
