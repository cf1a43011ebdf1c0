#!/usr/bin/env bash
# The main job: installs missing packages, builds, then runs the published studies and writes
# their tables and figures into results/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/build.sh"
build_dir=${UVMS_BUILD_DIR:-$root/build}
uvmsbench="$build_dir/studies/uvmsbench"
# The paper's case at its initial state xi0 = [2 2 0 10deg 20deg 0 0 0], at rest.
"$uvmsbench" model --state '{"xi":[2,2,0,0.17453292519943295,0.3490658503988659,0,0,0],"zeta":[0,0,0,0,0,0,0,0]}'
