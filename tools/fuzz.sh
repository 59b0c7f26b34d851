#!/usr/bin/env bash
# Builds and runs the libFuzzer targets of fuzz/ (docs/fuzzing.md) in build-fuzz/ (clang, ASan + UBSan).
#   tools/fuzz.sh build              configure and build every fuzz target (only them and what they link)
#   tools/fuzz.sh ci [seconds]       build; run every input of fuzz/regressions/<target>/ once, then
#                                    fuzz each target for `seconds` (default 5); fails on any finding
#   tools/fuzz.sh <target> [seconds] fuzz one target (default 600 s), e.g. `tools/fuzz.sh gltf 600`;
#                                    findings go to build-fuzz/findings/<target>/, the grown corpus
#                                    to build-fuzz/corpus/<target>/ (the seeds in fuzz/corpus/ stay)
#   tools/fuzz.sh list               the targets
# Environment: LUMIS_FUZZ_JOBS (default 1) parallel fuzzing processes for one target;
# LUMIS_FUZZ_KEEP_GOING=1 goes on after a finding (libFuzzer -fork mode), collecting them all;
# LUMIS_FUZZ_BUILD_DIR (default build-fuzz) another tree configured with -DLUMIS_BUILD_FUZZERS=ON
# (tools/test.sh --sanitize builds them in build-asan/ too); LUMIS_FUZZ_NO_BUILD=1 runs the
# targets as they are built.
set -euo pipefail
cd "$(dirname "$0")/.."

build_dir=${LUMIS_FUZZ_BUILD_DIR:-build-fuzz}
targets=(panorama gltf scene material mesh point_cloud intrinsics dual_fisheye mjpeg yuyv)
# The limits every run uses: an input that needs more memory or time than this is a finding.
fuzz_limits=(-rss_limit_mb=2048 -malloc_limit_mb=2048 -timeout=10)

dictionary_for() {
  case "$1" in
    gltf) echo fuzz/dict/gltf.dict ;;
    scene | material) echo fuzz/dict/json.dict ;;
    mesh | point_cloud) echo fuzz/dict/mesh.dict ;;
    intrinsics | dual_fisheye) echo fuzz/dict/opencv_storage.dict ;;
    *) echo "" ;;
  esac
}

build() {
  if [ "${LUMIS_FUZZ_NO_BUILD:-0}" = 1 ]; then
    return 0
  fi
  if ! command -v clang++ > /dev/null; then
    echo "lumis: the fuzz targets need clang++ (tools/setup.sh installs it)" >&2
    exit 1
  fi
  # A tree configured already (e.g. build-asan/ with its tests) keeps its configuration.
  if [ ! -f "$build_dir/CMakeCache.txt" ]; then
    CC=clang CXX=clang++ cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DLUMIS_BUILD_FUZZERS=ON -DLUMIS_BUILD_TESTS=OFF -DLUMIS_BUILD_BENCHMARKS=OFF > /dev/null
  fi
  cmake --build "$build_dir" --target lumis_fuzzers -j"${LUMIS_BUILD_JOBS:-$(nproc)}"
}

# fuzz_options <target>: the options every run of <target> shares.
fuzz_options() {
  local dict
  dict=$(dictionary_for "$1")
  local options=("${fuzz_limits[@]}" -print_final_stats=1)
  if [ -n "$dict" ]; then
    options+=(-dict="$dict")
  fi
  printf '%s\n' "${options[@]}"
}

# run_regressions <target>: every saved finding, once each; they must all pass now.
run_regressions() {
  local target=$1 dir=fuzz/regressions/$1
  [ -d "$dir" ] || return 0
  local inputs=()
  mapfile -t inputs < <(find "$dir" -type f ! -name '*.md' | sort)
  [ ${#inputs[@]} -gt 0 ] || return 0
  local log=$build_dir/logs/$target.regressions.log
  if ! "$build_dir/fuzz/fuzz_$target" "${fuzz_limits[@]}" "${inputs[@]}" > "$log" 2>&1; then
    tail -n 60 "$log" >&2
    echo "lumis: a regression input of fuzz/regressions/$target/ fails again (log: $log)" >&2
    return 1
  fi
  echo "lumis: fuzz_$target: ${#inputs[@]} regression inputs pass"
}

# run_fuzzer <target> <seconds> [jobs]: fuzz from the seeds, findings into build-fuzz/findings/.
run_fuzzer() {
  local target=$1 seconds=$2 jobs=${3:-1}
  local corpus=$build_dir/corpus/$target findings=$build_dir/findings/$target/
  local log=$build_dir/logs/$target.fuzz.log
  mkdir -p "$corpus" "$findings"
  local options=()
  mapfile -t options < <(fuzz_options "$target")
  local parallel=()
  if [ "${LUMIS_FUZZ_KEEP_GOING:-0}" = 1 ]; then
    parallel=(-fork="$jobs" -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1)
  elif [ "$jobs" -gt 1 ]; then
    parallel=(-jobs="$jobs" -workers="$jobs")
  fi
  # The grown corpus is kept in build-fuzz/ so that a longer run goes on where the last one stopped.
  if ! TMPDIR=$build_dir/tmp "$build_dir/fuzz/fuzz_$target" "${options[@]}" "${parallel[@]}" \
      -max_total_time="$seconds" -artifact_prefix="$findings" "$corpus" "fuzz/corpus/$target" > "$log" 2>&1; then
    grep -E "^(==[0-9]+==ERROR|SUMMARY|    #[0-3] )|Test unit written|deadly signal|out-of-memory|timeout" "$log" | head -n 40 >&2 || true
    echo "lumis: fuzz_$target found a failing input (log: $log, input in $findings)" >&2
    return 1
  fi
  local stats
  stats=$(grep -E "stat::number_of_executed_units|cov: " "$log" | tail -n 2 | tr -s ' ' | tr '\n' ' ')
  echo "lumis: fuzz_$target: ${seconds}s clean ($stats)"
}

mkdir -p "$build_dir/logs" "$build_dir/tmp"
command=${1:-ci}
case "$command" in
  list)
    printf '%s\n' "${targets[@]}"
    ;;
  build)
    build
    ;;
  ci)
    seconds=${2:-5}
    build
    failed=0
    for target in "${targets[@]}"; do
      run_regressions "$target" || failed=1
    done
    for target in "${targets[@]}"; do
      run_fuzzer "$target" "$seconds" || failed=1
    done
    exit $failed
    ;;
  *)
    if [[ ! " ${targets[*]} " == *" $command "* ]]; then
      echo "usage: tools/fuzz.sh build | ci [seconds] | list | <target> [seconds]; targets: ${targets[*]}" >&2
      exit 2
    fi
    seconds=${2:-600}
    [ -x "$build_dir/fuzz/fuzz_$command" ] || build
    run_regressions "$command" || true # reported; the run goes on
    run_fuzzer "$command" "$seconds" "${LUMIS_FUZZ_JOBS:-1}"
    ;;
esac
