# The example controller plugin, a MODULE loaded with dlopen. It carries its own copy of
# uvms_controllers and uvms_plant (static, position-independent), with every symbol hidden but
# the two entry points, so that nothing in it interposes on the loading program's copy.
#
# It builds in the tree (target uvms_example_controller_plugin) and, as a project of its own,
# against an installed uvmsbench (docs/install.md):
#   cmake -S controllers/example_plugin -B build-plugin -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build-plugin   # then: uvmsbench --plugin build-plugin/lib...so list
cmake_minimum_required(VERSION 3.25)
if(NOT DEFINED PROJECT_NAME)
  project(uvms_example_controller_plugin LANGUAGES CXX)
  set(CMAKE_CXX_EXTENSIONS OFF)
  if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  find_package(uvmsbench REQUIRED)  # C++20, the headers and the compile definitions with it
endif()

add_library(uvms_example_controller_plugin MODULE pd_gravity.cc)
target_link_libraries(uvms_example_controller_plugin PRIVATE uvmsbench::controllers)
set_target_properties(uvms_example_controller_plugin PROPERTIES
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_link_options(uvms_example_controller_plugin PRIVATE "LINKER:--exclude-libs,ALL")
