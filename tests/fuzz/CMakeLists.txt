# libFuzzer targets of the study, tune and model parsers (issue 11: no input may crash the
# program). Built by scripts/fuzz.sh in a build directory of its own, with clang and every
# library instrumented for the fuzzer's coverage:
#   CC=clang CXX=clang++ cmake -DUVMS_BUILD_FUZZERS=ON \
#     -DUVMS_SANITIZE=fuzzer-no-link,address,undefined ...
# CTest runs each seed corpus and each file of regressions/<target>/ once through its target.

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "UVMS_BUILD_FUZZERS needs clang (libFuzzer): configure with "
                      "CMAKE_CXX_COMPILER=clang++, or run scripts/fuzz.sh")
endif()
if(NOT UVMS_SANITIZERS MATCHES "fuzzer-no-link")
  message(FATAL_ERROR "UVMS_BUILD_FUZZERS needs the libraries built for the fuzzer's coverage: "
                      "configure with -DUVMS_SANITIZE=fuzzer-no-link,address,undefined")
endif()

# An object library, not a static one: nothing calls the custom mutator by name (libFuzzer
# finds it as a weak symbol), so a static archive would leave it out of the link.
add_library(uvms_fuzz_support OBJECT fuzz_support.cc json_mutator.cc)
target_link_libraries(uvms_fuzz_support PUBLIC uvms_plant)

set(UVMS_FUZZ_TARGETS study tune model)
set(fuzz_study_libs uvms_simulation)
set(fuzz_tune_libs uvms_tuning)
set(fuzz_model_libs uvms_plant)

foreach(target ${UVMS_FUZZ_TARGETS})
  add_executable(fuzz_${target} fuzz_${target}.cc)
  target_link_libraries(fuzz_${target} PRIVATE uvms_fuzz_support ${fuzz_${target}_libs})
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)

  # Every seed once (-runs=0: the corpus, then no mutation).
  add_test(NAME fuzz.seeds.${target}
    COMMAND fuzz_${target} -runs=0 -timeout=30 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  # Every input that once failed, as its own test.
  file(GLOB regressions CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target}/*)
  foreach(input ${regressions})
    get_filename_component(name ${input} NAME)
    add_test(NAME fuzz.regression.${target}.${name}
      COMMAND fuzz_${target} -timeout=30 ${input})
  endforeach()
endforeach()
set_tests_properties(fuzz.seeds.study fuzz.seeds.tune fuzz.seeds.model PROPERTIES TIMEOUT 300)
