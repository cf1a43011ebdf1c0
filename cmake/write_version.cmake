# Writes OUT, a header with the commit the build is made from, and rewrites it only when the
# commit or the dirty flag changed, so that a build at the same commit recompiles nothing.
# Run at every build by the uvms_version_header target (studies/cli/CMakeLists.txt):
#   cmake -DSOURCE_DIR=... -DOUT=... -P write_version.cmake
set(commit "unknown")
set(dirty "")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} -C ${SOURCE_DIR} rev-parse --short=12 HEAD
    OUTPUT_VARIABLE head OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE failed)
  if(NOT failed AND head)
    set(commit ${head})
    execute_process(COMMAND ${GIT_EXECUTABLE} -C ${SOURCE_DIR} status --porcelain
      --untracked-files=no OUTPUT_VARIABLE changes ERROR_QUIET)
    if(changes)
      set(dirty "-dirty")
    endif()
  endif()
endif()
set(text "// Written by cmake/write_version.cmake at build time; do not edit.\n#pragma once\n#define UVMS_GIT_COMMIT \"${commit}${dirty}\"\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUT} "${text}")
endif()
