# Every fenced code block of README.md and docs/*.md, run or checked on the built tree
# (tests/docs/code_blocks_test.py says how each kind is checked): the shell commands from a
# scratch folder laid out as the repository's root, the Python blocks with the built package,
# the JSON blocks against the schemas or read by the program, the C++ and CMake blocks against
# the files they copy. Nothing is built or written in the source tree. Of the plain build only,
# like tests/install: the docs are a user's path, and the sanitizer step would re-run studies
# that the Release step runs already.
if(UVMS_SANITIZE)
  return()
endif()
set(uvms_docs_args --source ${UVMS_SOURCE_ROOT} --build ${PROJECT_BINARY_DIR})
if(TARGET uvmsbench_python)
  list(APPEND uvms_docs_args --python ${UVMS_PYTHON_PACKAGE_DIR})
endif()
add_test(NAME docs.code_blocks
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/code_blocks_test.py ${uvms_docs_args})
set_tests_properties(docs.code_blocks PROPERTIES LABELS docs TIMEOUT 300
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg")

# README's and docs/results.md's generated sections are current: update_readme.py --check on the
# published tables, with the paper_helix trace written by the built program into a scratch root.
add_test(NAME docs.generated_current
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/generated_test.py
          --source ${UVMS_SOURCE_ROOT} --build ${PROJECT_BINARY_DIR})
set_tests_properties(docs.generated_current PROPERTIES LABELS docs TIMEOUT 300
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
