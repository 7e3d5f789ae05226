#!/usr/bin/env bash
# Installs everything splinemesh needs on a fresh Debian 12 machine: the
# Debian packages it builds against and the npm Khronos glTF-Validator the
# tests run. Safe to run again.
#   scripts/install-deps.sh [--wasm]
# --wasm also installs what web/ needs: for web/build-wasm.sh emscripten,
# node-acorn, dpkg-dev and deb-src lines for the Debian archive (OpenJPEG's
# source); for the browser tests chromium and web/'s npm packages (three,
# puppeteer-core, draco3d, pinned in web/package-lock.json) and gltf-transform
# (tools/baselines, for the viewer's Draco side).
set -euo pipefail
WASM=0
for arg in "$@"; do
  case "$arg" in
    --wasm) WASM=1 ;;
    *) echo "usage: scripts/install-deps.sh [--wasm]" >&2; exit 2 ;;
  esac
done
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
  libpng-dev libcairo2-dev fonts-dejavu-core libzstd-dev gnuplot-nox
  meshlab xvfb xauth libgl1-mesa-dri
  clang libclang-rt-14-dev
)
command -v node > /dev/null 2>&1 && command -v npm > /dev/null 2>&1 || PACKAGES+=(nodejs npm)
if [ "$WASM" -eq 1 ]; then
  PACKAGES+=(emscripten node-acorn dpkg-dev xz-utils chromium)
  # Source lines for the archives the binary packages come from.
  src=/etc/apt/sources.list.d/splinemesh-deb-src.sources
  if [ ! -f "$src" ] && [ ! -f "${src%.sources}.list" ]; then
    if [ -f /etc/apt/sources.list.d/debian.sources ]; then
      sed 's/^Types: deb$/Types: deb-src/' /etc/apt/sources.list.d/debian.sources | $SUDO tee "$src" > /dev/null
    elif [ -f /etc/apt/sources.list ]; then
      grep '^deb ' /etc/apt/sources.list | sed 's/^deb /deb-src /' |
        $SUDO tee "${src%.sources}.list" > /dev/null
    fi
  fi
fi
$SUDO apt-get update
$SUDO apt-get install -y --no-install-recommends "${PACKAGES[@]}"
npm ci --prefix tools/gltf-validator --no-audit --no-fund
if [ "$WASM" -eq 1 ]; then
  npm ci --prefix web --no-audit --no-fund
  # gltf-transform, for the viewer's Draco side (web/viewer/pair.js) and the browser test of it.
  npm ci --prefix tools/baselines --no-audit --no-fund
fi
