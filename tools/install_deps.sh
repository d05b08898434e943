#!/usr/bin/env bash
# Installs what zmpc needs from Debian's archive (Debian 12). Idempotent.
set -euo pipefail
packages=(build-essential cmake ninja-build pkg-config
          libeigen3-dev nlohmann-json3-dev libyaml-cpp-dev libcli11-dev
          libgtest-dev libgmock-dev libbenchmark-dev
          python3 python3-dev python3-numpy python3-pybind11 pybind11-dev python3-pytest
          python3-matplotlib
          clang libclang-rt-14-dev)  # the libFuzzer targets (tools/fuzz.sh)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
