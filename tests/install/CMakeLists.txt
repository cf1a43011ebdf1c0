# The install, a plugin built out of the tree against it, and the Debian package
# (install_test.py, docs/install.md). install.prefix installs the build into a scratch prefix
# here and install.plugin builds against it; install.deb packs and unpacks its own copy. Both
# first build what they install (`uvmsbench`; cpack's `preinstall`, that is all), a no-op after
# the build that runs before the tests.
set(uvms_install_test ${CMAKE_CURRENT_SOURCE_DIR}/install_test.py)
math(EXPR uvms_install_timeout "120 * ${UVMS_TEST_TIMEOUT_SCALE}")
foreach(case prefix plugin deb)
  add_test(NAME install.${case}
    COMMAND /usr/bin/python3 ${uvms_install_test} --case ${case} --build ${PROJECT_BINARY_DIR}
      --source ${UVMS_SOURCE_ROOT} --scratch ${CMAKE_CURRENT_BINARY_DIR}/scratch
      --version ${PROJECT_VERSION} --cxx ${CMAKE_CXX_COMPILER})
  set_tests_properties(install.${case} PROPERTIES LABELS install TIMEOUT ${uvms_install_timeout})
endforeach()
set_tests_properties(install.prefix PROPERTIES FIXTURES_SETUP uvms_install_prefix)
set_tests_properties(install.plugin PROPERTIES FIXTURES_REQUIRED uvms_install_prefix)
# Both install the whole build and build with both cores: never beside each other.
set_tests_properties(install.prefix install.deb PROPERTIES RESOURCE_LOCK uvms_install)
