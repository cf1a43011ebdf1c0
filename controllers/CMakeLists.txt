# uvms_controllers: the controller interface, the registry, every built-in law, the plugin ABI.
file(GLOB UVMS_CONTROLLER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(uvms_controllers ${UVMS_CONTROLLER_SOURCES})
target_link_libraries(uvms_controllers PUBLIC uvms_plant PRIVATE ${CMAKE_DL_LIBS})
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/example_plugin/CMakeLists.txt)
  add_subdirectory(example_plugin)
endif()
