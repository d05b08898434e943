#!/usr/bin/env bash
# The README's demo: installs, builds, and walks the shipped straight-walk scenario,
# writing trajectories, a summary and plots into out/straight.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install_deps.sh
bash tools/build.sh > /dev/null
"${BUILD_DIR:-build}/apps/zmpc/zmpc" walk examples/straight.yaml --out out/straight
