# uvms_benchmarks: one Google Benchmark program for the *_benchmark.cc files of this folder (plant
# dynamics, MuJoCo peers, controllers). `uvms_benchmarks --benchmark_format=json` feeds
# scripts/benchmark_ratios.py.
# One file a translation unit here, not unity batches: a timing program measures code compiled as
# it is everywhere else, with no inlining across files that a batch would allow.
set(CMAKE_UNITY_BUILD OFF)
include(${CMAKE_CURRENT_SOURCE_DIR}/mujoco_peer.cmake)

# benchmark_main.cc: the usual run, then the interleaved ratios to MuJoCo (peer_benchmark.cc) on
# stderr.
add_executable(uvms_benchmarks benchmark_main.cc benchmark_inputs.cc controller_benchmark.cc
  dynamics_benchmark.cc peer_benchmark.cc trial_benchmark.cc)
target_link_libraries(uvms_benchmarks PRIVATE uvms_scaleout benchmark::benchmark)
# The example plugin is timed beside the built-ins (controller_benchmark.cc).
target_compile_definitions(uvms_benchmarks PRIVATE
  UVMS_EXAMPLE_PLUGIN_PATH="$<TARGET_FILE:uvms_example_controller_plugin>")
add_dependencies(uvms_benchmarks uvms_example_controller_plugin)
if(UVMS_WITH_MUJOCO)
  target_link_libraries(uvms_benchmarks PRIVATE uvms_mujoco_peer)
  target_compile_definitions(uvms_benchmarks PRIVATE UVMS_WITH_MUJOCO=1)
  # Whole trials against MuJoCo's, interleaved (issue 14).
  target_sources(uvms_benchmarks PRIVATE trial_peer_benchmark.cc)
  target_link_libraries(uvms_benchmarks PRIVATE uvms_mujoco_trial)
endif()

# uvms_library_benchmark: the measurements of docs/libraries.md, the own statistics, FFT and Philox
# beside Boost.Math, FFTW and Random123. FFTW is GPL: this program alone links it, never the
# product, and it is built only where FFTW (pkg-config fftw3) and Random123's headers are found.
find_package(Boost 1.74 REQUIRED CONFIG)
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(FFTW3 QUIET IMPORTED_TARGET fftw3)
endif()
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h)
if(FFTW3_FOUND AND RANDOM123_INCLUDE_DIR)
  add_executable(uvms_library_benchmark library_benchmark.cc)
  target_include_directories(uvms_library_benchmark PRIVATE ${RANDOM123_INCLUDE_DIR})
  target_link_libraries(uvms_library_benchmark PRIVATE uvms_analysis Boost::headers
    PkgConfig::FFTW3 benchmark::benchmark)
else()
  message(STATUS "FFTW (pkg-config fftw3) or Random123 not found: no uvms_library_benchmark")
endif()

# uvms_work_precision: the work-precision diagram (docs/integrators.md section 4), error of the
# tracking RMS against a reference solution versus CPU time, for CVODE and RK4 through the study
# API; writes results/work_precision.json, drawn by scripts/plot_work_precision.py.
add_executable(uvms_work_precision work_precision.cc)
target_link_libraries(uvms_work_precision PRIVATE uvms_scaleout)

# uvms_work_precision_rigid: the rigid case of the work-precision diagram (issue 14): the paper
# trial on the rigid plant under MuJoCo's RK4 and Euler and our RK4, against our RK4 at 0.05 ms;
# writes results/work_precision_rigid.json in the shape of results/work_precision.json.
if(UVMS_WITH_MUJOCO)
  add_executable(uvms_work_precision_rigid work_precision_rigid.cc)
  target_link_libraries(uvms_work_precision_rigid PRIVATE uvms_mujoco_trial uvms_scaleout)
endif()
