#!/usr/bin/env bash
# Installs the Debian 12 packages gtforge needs to build, test and run its demo.
# clang + libclang-rt-14-dev: the libFuzzer targets (scripts/fuzz.sh; it uses ccache when installed).
# slurm-wlm + munge: `gtforge slurm render`'s cluster test (tests/slurm_cluster_test.sh starts its own
# one-node Slurm; nothing is started at install time by gtforge).
# Run as root (or with sudo). Safe to run again: apt-get skips what is installed.
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
PACKAGES=(
  build-essential cmake pkg-config
  libeigen3-dev libembree-dev libassimp-dev libtinygltf-dev libstb-dev
  libopencv-dev libopencv-contrib-dev libopenexr-dev libcgal-dev
  libcli11-dev nlohmann-json3-dev libgtest-dev libyaml-cpp-dev
  zlib1g-dev libjpeg-dev libspng-dev assimp-testmodels python3-numpy
  python3-dev pybind11-dev python3-torch
  clang libclang-rt-14-dev
  slurm-wlm munge
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "all build dependencies are installed"
fi
