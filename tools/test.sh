#!/usr/bin/env bash
# The test command of the README: installs the dependencies, builds, runs every test.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install_deps.sh
bash tools/build.sh
build_dir=${BUILD_DIR:-build}
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)"

# The installed package works downstream: install to a prefix, build a consumer against it.
prefix="$PWD/$build_dir/install-check"
rm -rf "$prefix" "$build_dir/consumer"
cmake --install "$build_dir" --prefix "$prefix" > /dev/null
cmake -S tests/consumer -B "$build_dir/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" > /dev/null
cmake --build "$build_dir/consumer" > /dev/null
"$build_dir/consumer/consumer"
