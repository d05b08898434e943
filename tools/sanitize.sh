#!/usr/bin/env bash
# The whole test suite under AddressSanitizer and UndefinedBehaviorSanitizer
# (docs/robustness.md, Sec. 5): builds with -DZMPC_SANITIZE=ON into ${ASAN_BUILD_DIR:-build-asan}
# (RelWithDebInfo, no microbenchmarks; the Python tests run with libasan preloaded, see
# python/CMakeLists.txt), then runs ctest there. Extra arguments go to ctest (-R robustness).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${ASAN_BUILD_DIR:-build-asan}
jobs=${JOBS:-$(nproc)}
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DZMPC_SANITIZE=ON \
      -DZMPC_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build "$build_dir" -j "$jobs"
# Every finding is fatal; leaks are findings too.
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
ctest --test-dir "$build_dir" --output-on-failure -j "$jobs" "$@"
