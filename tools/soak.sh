#!/usr/bin/env bash
# The soak test's long form (docs/robustness.md, Sec. 4): one simulated hour of closed-loop
# walking at 100 Hz (360,000 QPs, hot start), Release build in ${SOAK_BUILD_DIR:-build-soak}.
# Usage: tools/soak.sh [SECONDS] (default 3600). Prints QPs, failures, solve times, RSS.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-3600}
build_dir=${SOAK_BUILD_DIR:-build-soak}
jobs=${JOBS:-$(nproc)}
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DZMPC_BUILD_BENCHMARKS=OFF \
      -DZMPC_BUILD_PYTHON=OFF -DZMPC_BUILD_APPS=OFF > /dev/null
cmake --build "$build_dir" -j "$jobs" --target test_robustness_soak
ZMPC_SOAK_SECONDS=$seconds "$build_dir/tests/robustness/test_robustness_soak" \
  --gtest_filter='Soak.ClosedLoop*'
