# Style rules a script can check (issue 28), on Debian's python3; nothing to build.
# style_function_lengths: no function over 80 lines in the tracked C++ and Python without a
# "// Long: ..." or "# Long: ..." reason on the line above it (scripts/dev/function_lengths.py).
# style_function_lengths_checker: the checker itself on fixtures, so that it can fail.
add_test(NAME style_function_lengths
  COMMAND /usr/bin/python3 ${UVMS_SOURCE_ROOT}/scripts/dev/function_lengths.py
          --root ${UVMS_SOURCE_ROOT})
add_test(NAME style_function_lengths_checker
  COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
          ${UVMS_SOURCE_ROOT}/tests/style/function_lengths_test.py)
set_tests_properties(style_function_lengths style_function_lengths_checker PROPERTIES
  LABELS style TIMEOUT 60 ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
