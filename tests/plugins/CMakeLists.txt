# Controller plugins that misbehave on purpose, loaded by tests/faults/: a controller that throws
# from Step(), one that returns a NaN torque, and plugins the loader must refuse (another ABI
# version, a name a built-in holds, a registration that throws). Each is built like
# controllers/example_plugin/: a MODULE with its own hidden copy of uvms_controllers.
function(uvms_add_test_plugin name source)
  add_library(${name} MODULE ${source})
  target_link_libraries(${name} PRIVATE uvms_controllers)
  target_include_directories(${name} PRIVATE ${UVMS_SOURCE_ROOT})
  set_target_properties(${name} PROPERTIES
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  target_link_options(${name} PRIVATE "LINKER:--exclude-libs,ALL")
endfunction()

uvms_add_test_plugin(uvms_fault_throw_plugin throwing_controller_plugin.cc)
uvms_add_test_plugin(uvms_fault_nan_plugin nan_torque_plugin.cc)
uvms_add_test_plugin(uvms_fault_wrong_abi_plugin wrong_abi_plugin.cc)
uvms_add_test_plugin(uvms_fault_taken_name_plugin taken_name_plugin.cc)
uvms_add_test_plugin(uvms_fault_throwing_registration_plugin throwing_registration_plugin.cc)
