#!/usr/bin/env bash
# Builds the WebAssembly decoder into web/dist/splinemesh_decoder.js (one file,
# the .wasm embedded; browsers, workers and Node) with Debian's emscripten.
#
#   web/build-wasm.sh [BUILD_DIR]     (default: build-wasm)
#
# Needs: emscripten and node-acorn (apt), and OpenJPEG's source: Debian's
# source package of the libopenjp2-7-dev we build against, fetched with
# `apt-get source openjpeg2` (deb-src lines in the apt sources; scripts/
# install-deps.sh --wasm adds them), or OPENJPEG_SRC=DIR for an unpacked one.
# Eigen comes from libeigen3-dev's headers.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$(realpath -m "${1:-$root/build-wasm}")"
export NODE_PATH="${NODE_PATH:-/usr/share/nodejs}"  # emscripten 3.1.6's tools under Node 20
mkdir -p "$build"

# 1. OpenJPEG for WebAssembly (its library only).
src="${OPENJPEG_SRC:-}"
if [ -z "$src" ]; then
  src="$build/openjpeg-src"
  if [ ! -f "$src/CMakeLists.txt" ]; then
    rm -rf "$build/openjpeg-dl" && mkdir -p "$build/openjpeg-dl"
    (cd "$build/openjpeg-dl" && apt-get source --download-only openjpeg2 > /dev/null) || {
      echo "build-wasm: cannot fetch OpenJPEG's source (apt-get source openjpeg2): add deb-src lines" \
           "(scripts/install-deps.sh --wasm) or set OPENJPEG_SRC" >&2
      exit 1
    }
    dpkg-source -x "$build"/openjpeg-dl/openjpeg2_*.dsc "$src" > /dev/null
  fi
fi
prefix="$build/openjpeg"
if [ ! -f "$prefix/lib/libopenjp2.a" ]; then
  emcmake cmake -S "$src" -B "$build/openjpeg-build" -DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=OFF \
    -DBUILD_STATIC_LIBS=ON -DBUILD_CODEC=OFF -DBUILD_TESTING=OFF -DCMAKE_INSTALL_PREFIX="$prefix" > /dev/null
  cmake --build "$build/openjpeg-build" -j2 --target install > /dev/null
fi

# 2. The decoder.
emcmake cmake -S "$root" -B "$build/decoder" -DCMAKE_BUILD_TYPE=Release -DSPLINEMESH_DECODER_ONLY=ON \
  -DSPLINEMESH_BUILD_TESTS=OFF -DSPLINEMESH_BUILD_BENCHMARKS=OFF -DOPENJPEG_WASM_PREFIX="$prefix" \
  -DEigen3_DIR=/usr/share/eigen3/cmake -DCMAKE_FIND_ROOT_PATH_MODE_PACKAGE=BOTH > /dev/null
cmake --build "$build/decoder" -j2 --target splinemesh_wasm
mkdir -p "$root/web/dist"
cp "$build/decoder/web/splinemesh_decoder.js" "$root/web/dist/"
cp "$root/web/splinemesh.js" "$root/web/dist/"
echo "web/dist/splinemesh_decoder.js: $(stat -c %s "$root/web/dist/splinemesh_decoder.js") bytes," \
     "$(gzip -9c "$root/web/dist/splinemesh_decoder.js" | wc -c) gzipped"
