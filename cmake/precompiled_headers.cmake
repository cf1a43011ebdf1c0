# Precompiled headers: Eigen, nlohmann_json, the standard library and, for the test programs,
# GoogleTest are parsed once per build instead of once per translation unit (about 4 s of CPU
# each, a fifth of a typical test file's compile; docs/performance.md, "Build time").
#
# Three owners, because a GCC precompiled header is refused by a translation unit compiled with
# other code-generation settings (-Winvalid-pch): the static and object libraries are compiled
# with -fPIC, the programs with -fPIE, and only the tests see GoogleTest's headers. Every other
# target reuses its owner's header (REUSE_FROM), so the header is built three times in all. The
# owners link nothing of the project's, so their command lines carry only the definitions every
# target shares (EIGEN_RUNTIME_NO_MALLOC, the sanitizers); the extra definitions of a target
# (UVMS_SOURCE_DIR, ...) do not appear in the headers, which both GCC and clang accept.
#
# Left out: MODULE libraries (the plugins and the Python module are built with hidden visibility,
# which the header would have to match) and imported targets.
set(UVMS_PCH_HEADERS
  <algorithm> <array> <cmath> <cstdint> <functional> <limits> <map> <memory> <optional>
  <sstream> <string> <string_view> <utility> <vector>
  <Eigen/Core> <Eigen/Dense> <nlohmann/json.hpp>)

set(uvms_pch_dir ${CMAKE_CURRENT_LIST_DIR}/pch)
add_library(uvms_pch_library STATIC ${uvms_pch_dir}/library.cc)
target_link_libraries(uvms_pch_library PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json)
target_precompile_headers(uvms_pch_library PRIVATE ${UVMS_PCH_HEADERS})
add_executable(uvms_pch_program ${uvms_pch_dir}/program.cc)
target_link_libraries(uvms_pch_program PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json)
target_precompile_headers(uvms_pch_program PRIVATE ${UVMS_PCH_HEADERS})
if(UVMS_BUILD_TESTS)
  add_executable(uvms_pch_test_program ${uvms_pch_dir}/test_program.cc)
  target_link_libraries(uvms_pch_test_program PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json
    GTest::gtest GTest::gmock)
  target_precompile_headers(uvms_pch_test_program PRIVATE ${UVMS_PCH_HEADERS}
    <gtest/gtest.h> <gmock/gmock.h>)
endif()

# Gives every C++ library and program of the tree its owner's precompiled header.
function(uvms_use_precompiled_headers)
  foreach(target ${UVMS_ALL_TARGETS})
    if(target MATCHES "^uvms_pch_")
      continue()
    endif()
    get_target_property(type ${target} TYPE)
    get_target_property(libraries ${target} LINK_LIBRARIES)
    if(type STREQUAL "STATIC_LIBRARY" OR type STREQUAL "OBJECT_LIBRARY")
      target_precompile_headers(${target} REUSE_FROM uvms_pch_library)
    elseif(type STREQUAL "EXECUTABLE")
      if(TARGET uvms_pch_test_program AND "GTest::gtest" IN_LIST libraries)
        target_precompile_headers(${target} REUSE_FROM uvms_pch_test_program)
      else()
        target_precompile_headers(${target} REUSE_FROM uvms_pch_program)
      endif()
    endif()
  endforeach()
endfunction()
