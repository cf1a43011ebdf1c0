#!/usr/bin/env bash
# Builds the libFuzzer targets of the study, tune and model parsers (tests/fuzz) with clang,
# ASan and UBSan in their own build directory (default build-fuzz/, or UVMS_FUZZ_BUILD_DIR),
# replays the seed corpora and every regression input (CTest), then fuzzes each target for
# UVMS_FUZZ_SECONDS (default 60) seconds. Exits non-zero on any finding: an exception other than
# uvms::InputError, a crash, a sanitizer report, a leak, a hang (> 10 s on one input) or more
# than 2 GiB of memory. A finding's input is kept under BUILD_DIR/fuzz/TARGET/findings/; once
# fixed, it belongs in tests/fuzz/regressions/TARGET/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build_dir=${UVMS_FUZZ_BUILD_DIR:-$root/build-fuzz}
seconds=${UVMS_FUZZ_SECONDS:-60}
targets=${UVMS_FUZZ_TARGETS:-study tune model}
jobs=${UVMS_JOBS:-$(nproc)}

"$root/scripts/install_deps.sh" --fuzz

# -O1 -g without -DNDEBUG: the assertions of Eigen and nlohmann::json (an index out of range, a
# missing key read through a const operator[]) stay on, each one a finding. The fuzz targets
# need nothing of MPI, MuJoCo, the tests or the benchmarks.
start=$(date +%s)
generator=()
[ -f "$build_dir/CMakeCache.txt" ] || generator=(-G Ninja)
cmake -S "$root" -B "$build_dir" "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DUVMS_SANITIZE=fuzzer-no-link,address,undefined -DUVMS_BUILD_FUZZERS=ON \
  -DUVMS_BUILD_TESTS=OFF -DUVMS_BUILD_BENCHMARKS=OFF -DUVMS_WITH_MUJOCO=OFF -DUVMS_WITH_MPI=OFF \
  >/dev/null
fuzz_binaries=()
for target in $targets; do fuzz_binaries+=("fuzz_$target"); done
cmake --build "$build_dir" -j "$jobs" --target "${fuzz_binaries[@]}"
built=$(date +%s)

export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:report_error_type=1"

# The seeds and the regression inputs, each once.
ctest --test-dir "$build_dir" --output-on-failure -j "$jobs" -R '^fuzz\.'

# The dictionaries as the parsers' sources are now; the committed ones serve manual runs.
dicts="$build_dir/fuzz/dicts"
/usr/bin/python3 "$root/tests/fuzz/make_dict.py" --out "$dicts"
/usr/bin/python3 "$root/tests/fuzz/make_dict.py" --check ||
  echo "fuzz.sh: note: the committed dictionaries are older than the parsers (fuzzing uses fresh ones)"

# 128 KiB for every target: room for 65,536 levels of nested arrays ("[" and "]" each, 2 bytes a
# level). A recursive json dump overflows the 8 MiB stack at about 12,400 levels in this build
# (clang -O1, ASan and UBSan; 25 KB of input) and at 52,356 in the Release build (issue 28,
# measured), so the old 16 KiB of study and 8 KiB of tune could never show that crash. The
# readers refuse more than 64 levels (common/json_reader.h), which a few hundred bytes reach; the
# length is there so that a JSON path that bypasses that limit still shows as a crash. The seeds
# are at most 34 KB; libFuzzer grows inputs only as far as they add coverage.
declare -A max_len=([study]=131072 [tune]=131072 [model]=131072)
status=0
summary=()
for target in $targets; do
  work="$build_dir/fuzz/$target"
  mkdir -p "$work/corpus" "$work/findings"
  log="$work/fuzz.log"
  echo "fuzz.sh: fuzzing $target for $seconds s"
  target_status=0
  # The first folder collects the inputs that add coverage; the seeds are only read.
  "$build_dir/tests/fuzz/fuzz_$target" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -max_len="${max_len[$target]}" -dict="$dicts/$target.dict" \
    -artifact_prefix="$work/findings/" -print_final_stats=1 \
    "$work/corpus" "$root/tests/fuzz/corpus/$target" >"$log" 2>&1 || target_status=$?
  executions=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  coverage=$(grep -o 'cov: [0-9]* ft: [0-9]*' "$log" | tail -1 || true)
  corpus=$(find "$work/corpus" -type f | wc -l)
  line="$target: ${executions:-?} executions, ${rate:-?}/s, ${coverage:-no coverage line}, corpus $corpus"
  if [ "$target_status" -ne 0 ]; then
    status=1
    line+=", FINDING (exit $target_status)"
    echo "fuzz.sh: $target found a failing input; the end of $log:" >&2
    grep -v '^#[0-9]' "$log" | tail -60 >&2 || true
    for input in "$work/findings"/*; do
      [ -e "$input" ] && echo "fuzz.sh: reproduce with: $build_dir/tests/fuzz/fuzz_$target $input" >&2
    done
  fi
  summary+=("$line")
done
finished=$(date +%s)

echo "fuzz.sh: build $((built - start)) s, fuzzing $((finished - built)) s"
for line in "${summary[@]}"; do echo "fuzz.sh: $line"; done
exit "$status"
