#!/usr/bin/env bash
# Installs everything splinemesh needs on a fresh Debian 12 machine: the
# Debian packages it builds against and the npm Khronos glTF-Validator the
# tests run. Safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; fi
export DEBIAN_FRONTEND=noninteractive
PACKAGES=(
  build-essential cmake pkg-config
  libtinygltf-dev nlohmann-json3-dev libcli11-dev
  libdraco-dev draco
  libopenjp2-7-dev libeigen3-dev libmetis-dev libmeshoptimizer-dev libembree-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libpng-dev libzstd-dev gnuplot-nox
  meshlab xvfb xauth libgl1-mesa-dri
  clang libclang-rt-14-dev
)
command -v node > /dev/null 2>&1 && command -v npm > /dev/null 2>&1 || PACKAGES+=(nodejs npm)
$SUDO apt-get update
$SUDO apt-get install -y --no-install-recommends "${PACKAGES[@]}"
npm ci --prefix tools/gltf-validator --no-audit --no-fund
