#!/usr/bin/env bash
# Installs what is missing, builds everything and runs every test (what CI runs).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)"
# The benchmarks must keep running (their figures are in docs/, never asserted).
smoke() {
  if ! "$@" --benchmark_min_time=0.01 > build/bench_smoke.log 2>&1; then
    cat build/bench_smoke.log >&2
    echo "lumis: $1 failed" >&2
    exit 1
  fi
}
smoke build/bench/bench_lights --benchmark_filter='/1024/'
smoke build/bench/bench_pipeline --benchmark_filter='scene:0/moving:1/mjpeg:0'
smoke build/bench/bench_stitch --benchmark_filter='1024'
echo "lumis: all tests passed"
