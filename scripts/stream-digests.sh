#!/usr/bin/env bash
# Prints a SHA-256 per encoded output and per decoding of it, for checking
# that a change leaves the streams and the decoded meshes byte-identical: run
# it before and after, then diff the two lists.
#
#   scripts/stream-digests.sh BUILD_DIR [SHARED_DIR] > digests.txt
#
# Encodes every mesh of SHARED_DIR/meshes (default ../shared) in mode tg,
# plain bspline, refined bspline and the default rate control at 4 bits per
# vertex, the smaller ones within an error bound, near-lossless and at a bspline
# rate, and every glTF asset of SHARED_DIR/gltf with the defaults. Also lists
# the golden streams of tests/golden.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:?usage: scripts/stream-digests.sh BUILD_DIR [SHARED_DIR]}
SHARED=${2:-../shared}
CLI="$BUILD/converter/splinemesh"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

sha256sum tests/golden/*.splm | awk '{print $1, "golden/" substr($2, index($2, "golden/") + 7)}'

run() {  # name input options...
  local name=$1 in=$2
  shift 2
  if "$CLI" encode "$in" "$TMP/out.glb" -q "$@" > "$TMP/log" 2>&1; then
    echo "$(sha256sum < "$TMP/out.glb" | cut -c1-64) $name"
    if "$CLI" decode "$TMP/out.glb" "$TMP/out.glb.ply" -q > "$TMP/log" 2>&1; then
      echo "$(sha256sum < "$TMP/out.glb.ply" | cut -c1-64) $name decoded"
    else
      echo "error $name decoded: $(head -c 200 "$TMP/log" | tr '\n' ' ')"
    fi
  else
    echo "error $name: $(head -c 200 "$TMP/log" | tr '\n' ' ')"
  fi
}

for mesh in "$SHARED"/meshes/*.obj; do
  base=$(basename "$mesh" .obj)
  run "$base tg-qp12" "$mesh" --mode tg --qp 12
  run "$base bspline" "$mesh" --mode bspline
  run "$base bspline-refine-qp10" "$mesh" --mode bspline --refine-qp 10
  run "$base auto-bpv4" "$mesh" --bpv 4
done
# The rate control's other goals, on the smaller meshes (each search takes
# seconds).
for base in fandisk homer teapot woody beetle; do
  mesh="$SHARED/meshes/$base.obj"
  [ -e "$mesh" ] || continue
  run "$base max-error-0.005" "$mesh" --max-error 0.005
  run "$base near-lossless-8" "$mesh" --near-lossless 8
  run "$base bspline-bpv3" "$mesh" --mode bspline --bpv 3
  run "$base tg-max-error-0.002" "$mesh" --mode tg --max-error 0.002
done
find "$SHARED/gltf" \( -name '*.gltf' -o -name '*.glb' \) | sort | while read -r asset; do
  run "gltf:${asset#"$SHARED"/gltf/}" "$asset"
done
