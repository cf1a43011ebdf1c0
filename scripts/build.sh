#!/usr/bin/env bash
# Installs missing packages, then configures and builds uvmsbench in build/ (Release). Extra
# arguments go to `cmake --build`, e.g. `scripts/build.sh --target uvms_tests`.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install_deps.sh"
build_dir=${UVMS_BUILD_DIR:-$root/build}
# Ninja (Debian's ninja-build) for a new build folder; a folder configured before keeps its
# generator, which CMake cannot change in place.
generator=()
[ -f "$build_dir/CMakeCache.txt" ] || generator=(-G Ninja)
cmake -S "$root" -B "$build_dir" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build_dir" -j "$(nproc)" "$@"
