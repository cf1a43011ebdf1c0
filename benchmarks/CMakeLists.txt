# uvms_benchmarks: one Google Benchmark program for the *_benchmark.cc files of this folder (plant
# dynamics, MuJoCo peers, controllers). `uvms_benchmarks --benchmark_format=json` feeds
# scripts/benchmark_ratios.py.
include(${CMAKE_CURRENT_SOURCE_DIR}/mujoco_peer.cmake)

# benchmark_main.cc: the usual run, then the ratios to MuJoCo on stderr.
add_executable(uvms_benchmarks benchmark_main.cc controller_benchmark.cc dynamics_benchmark.cc
  trial_benchmark.cc)
target_link_libraries(uvms_benchmarks PRIVATE uvms_scaleout benchmark::benchmark)
# The example plugin is timed beside the built-ins (controller_benchmark.cc).
target_compile_definitions(uvms_benchmarks PRIVATE
  UVMS_EXAMPLE_PLUGIN_PATH="$<TARGET_FILE:uvms_example_controller_plugin>")
add_dependencies(uvms_benchmarks uvms_example_controller_plugin)
if(UVMS_WITH_MUJOCO)
  target_link_libraries(uvms_benchmarks PRIVATE uvms_mujoco_peer)
  target_compile_definitions(uvms_benchmarks PRIVATE UVMS_WITH_MUJOCO=1)
endif()
