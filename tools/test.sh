#!/usr/bin/env bash
# The test command of the README (and of .ci/run): installs the dependencies, builds, runs
# every test, checks the installed package, then the robustness stages (docs/robustness.md):
# the whole suite under AddressSanitizer + UndefinedBehaviorSanitizer, and each libFuzzer
# target for its share of FUZZ_SECONDS (60 in all). ZMPC_SKIP_SANITIZE=1 / ZMPC_SKIP_FUZZ=1
# leave a stage out (for a quick local run; CI runs them all).
set -euo pipefail
cd "$(dirname "$0")/.."
stage() { echo "== test.sh: $1 ($(date -u +%H:%M:%S), ${SECONDS} s so far)"; }
stage "dependencies"
bash tools/install_deps.sh
stage "build"
bash tools/build.sh
build_dir=${BUILD_DIR:-build}
stage "tests"
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)"

# The installed package works downstream: install to a prefix, build a consumer against it.
stage "install check"
prefix="$PWD/$build_dir/install-check"
rm -rf "$prefix" "$build_dir/consumer"
cmake --install "$build_dir" --prefix "$prefix" > /dev/null
cmake -S tests/consumer -B "$build_dir/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" > /dev/null
cmake --build "$build_dir/consumer" > /dev/null
"$build_dir/consumer/consumer"

if [ "${ZMPC_SKIP_SANITIZE:-0}" != 1 ]; then
  stage "sanitizers (tools/sanitize.sh)"
  ASAN_BUILD_DIR=${ASAN_BUILD_DIR:-$build_dir-asan} bash tools/sanitize.sh
fi
if [ "${ZMPC_SKIP_FUZZ:-0}" != 1 ]; then
  stage "fuzzing (tools/fuzz.sh)"
  FUZZ_BUILD_DIR=${FUZZ_BUILD_DIR:-$build_dir-fuzz} bash tools/fuzz.sh "${FUZZ_SECONDS:-60}"
fi
stage "done"
