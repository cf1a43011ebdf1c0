#!/usr/bin/env bash
# The whole test suite: installs missing packages, builds what the tests run (the uvms_tests
# target: everything but the benchmark programs, which `scripts/build.sh` builds and .ci/run
# compiles as a step of its own), runs every test with CTest.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/build.sh" --target uvms_tests
build_dir=${UVMS_BUILD_DIR:-$root/build}
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)" "$@"
