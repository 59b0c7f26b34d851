#!/usr/bin/env bash
# Installs what is missing, builds everything and runs every test (what CI runs), then runs every
# fuzz target briefly (tools/fuzz.sh ci: its regression inputs, then 5 s of fuzzing each).
#   tools/test.sh             the Release build in build/, the benchmarks' smoke runs, the fuzzers
#   tools/test.sh --sanitize  an AddressSanitizer + UBSan build in build-asan/ and every test under it
#                             (docs/fuzzing.md)
set -euo pipefail
cd "$(dirname "$0")/.."

sanitize() {
  tools/setup.sh
  # clang with the fuzz configuration (fuzz/instrumentation.cmake: ASan + UBSan + coverage, -O1),
  # so the same tree also builds the fuzz targets. The flags are exported as well for the
  # embedding test's own out-of-tree build (tests/cli/check_embedding.cmake), which links the
  # instrumented libraries.
  export CC=clang CXX=clang++
  export CXXFLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer"
  export LDFLAGS="-fsanitize=address,undefined"
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Release -DLUMIS_BUILD_FUZZERS=ON \
    -DLUMIS_WERROR=OFF -DLUMIS_BUILD_BENCHMARKS=OFF > /dev/null
  cmake --build build-asan -j"${LUMIS_BUILD_JOBS:-$(nproc)}"
  # Keeps Mesa's driver loaded until exit so LeakSanitizer sees into it (tools/sanitize_shim.c).
  cc -shared -fPIC -O2 -o build-asan/libdlclose_noop.so tools/sanitize_shim.c
  export LD_PRELOAD=$PWD/build-asan/libdlclose_noop.so
  export ASAN_OPTIONS=detect_leaks=1:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  # Third-party leaks only, each explained in the file.
  export LSAN_OPTIONS=suppressions=$PWD/tools/lsan.supp:print_suppressions=0
  ctest --test-dir build-asan --output-on-failure -j"$(nproc)"
  echo "lumis: all tests passed under AddressSanitizer + UBSan"
}

if [ "${1:-}" = "--sanitize" ]; then
  sanitize
  exit 0
fi

tools/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)"
# A machine without EGL runs `ctest -LE gl`: with EGL's vendor library hidden, every test not
# labelled gl must still pass (a test that renders without the label fails here).
__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent/egl_vendor.json \
  ctest --test-dir build --output-on-failure -j"$(nproc)" -LE gl > build/no_egl.log 2>&1 ||
  { tail -n 60 build/no_egl.log >&2; echo "lumis: a test without the gl label needs EGL" >&2; exit 1; }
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
smoke build/bench/bench_ar_frame --benchmark_filter='Static|MovingLight'
# Every loader and decoder of outside input under libFuzzer + ASan + UBSan (docs/fuzzing.md).
tools/fuzz.sh ci 5
echo "lumis: all tests passed"
