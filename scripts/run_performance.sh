#!/usr/bin/env bash
# The performance campaign beside the studies (issue 14; about 12 minutes on 2 quiet cores):
#   - the work-precision diagram: CVODE Adams and BDF over rtol, RK4 at 1-8 substeps on the
#     paper trial and a compare_current trial, MuJoCo's RK4 and Euler on the rigid case
#     (results/work_precision.json, results/work_precision_rigid.json,
#     results/figures/work_precision.png; docs/integrators.md section 4);
#   - the scaling benchmark: time against duration, trials, threads and MPI ranks, and peak
#     memory per rank against rows (results/benchmarks/scaling.json, results/figures/scaling.png;
#     docs/scaling.md). UVMS_SCALING_FULL=1 adds the 10^5-row memory run (a few minutes more).
# Timings move with the machine's load: run it on a quiet machine (`uptime` below 1).
# The benchmarks and their ratios to MuJoCo are part of scripts/run_studies.sh.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/build.sh"
build_dir=${UVMS_BUILD_DIR:-$root/build}
cd "$root"
mkdir -p results/figures results/benchmarks

echo "== work-precision" >&2
"$build_dir/benchmarks/uvms_work_precision" --out results/work_precision.json
"$build_dir/benchmarks/uvms_work_precision_rigid" --out results/work_precision_rigid.json
/usr/bin/python3 scripts/plot_work_precision.py results/work_precision.json \
  results/work_precision_rigid.json --out results/figures/work_precision.png

echo "== scaling" >&2
full=()
if [ -n "${UVMS_SCALING_FULL:-}" ]; then full=(--full); fi
/usr/bin/python3 scripts/scaling.py --uvmsbench "$build_dir/studies/uvmsbench" \
  --out results/benchmarks/scaling.json "${full[@]}"
/usr/bin/python3 scripts/plot_scaling.py --in results/benchmarks/scaling.json \
  --out results/figures/scaling.png
/usr/bin/python3 scripts/validate_results.py --quiet results
/usr/bin/python3 scripts/validate_results.py --quiet --schemas results/benchmarks \
  results/benchmarks/scaling.json
echo "results/ performance tables and figures updated" >&2
