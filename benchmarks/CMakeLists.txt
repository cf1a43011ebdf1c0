# uvms_benchmarks: one Google Benchmark program for every *_benchmark.cc in this folder (plant
# dynamics, MuJoCo peers, controllers). `uvms_benchmarks --benchmark_format=json` feeds
# scripts/benchmark_ratios.py.
include(${CMAKE_CURRENT_SOURCE_DIR}/mujoco_peer.cmake)

file(GLOB UVMS_BENCHMARK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cc)
if(UVMS_BENCHMARK_SOURCES)
  # benchmark_main.cc: the usual run, then the ratios to MuJoCo on stderr.
  add_executable(uvms_benchmarks benchmark_main.cc ${UVMS_BENCHMARK_SOURCES})
  target_link_libraries(uvms_benchmarks PRIVATE uvms_studies benchmark::benchmark)
  # The example plugin is timed beside the built-ins (controller_benchmark.cc).
  target_compile_definitions(uvms_benchmarks PRIVATE
    UVMS_EXAMPLE_PLUGIN_PATH="$<TARGET_FILE:uvms_example_controller_plugin>")
  add_dependencies(uvms_benchmarks uvms_example_controller_plugin)
  if(UVMS_WITH_MUJOCO)
    target_link_libraries(uvms_benchmarks PRIVATE uvms_mujoco_peer)
    target_compile_definitions(uvms_benchmarks PRIVATE UVMS_WITH_MUJOCO=1)
  endif()
endif()
