#!/usr/bin/env bash
# Encode / decode time and peak memory at growing vertex counts, whole
# process, splinemesh next to the Draco command-line tools.
#
#   bench/scale.sh BUILD_DIR [MESH] [SPLITS]
#
# MESH (default ../shared/meshes/homer.obj) is split by
# `splinemesh_bench subdivide --split K` for every K in SPLITS (default
# "1 4 13": homer gives 6k, 96k and 1.01M vertices). For each mesh:
# `splinemesh encode --mode bspline --bpv 3` (the rate search included),
# `splinemesh decode` to PLY, and `draco_encoder -cl 10 -qp 11` /
# `draco_decoder` to PLY. Needs GNU time (`apt-get install time`) and the
# draco tools (`apt-get install draco`). Prints a Markdown table.
set -euo pipefail
build=${1:?usage: bench/scale.sh BUILD_DIR [MESH] [SPLITS]}
here=$(cd "$(dirname "$0")" && pwd)
mesh=${2:-$here/../../shared/meshes/homer.obj}
splits=${3:-1 4 13}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
run() {  # prints "seconds max_rss_MB"
  /usr/bin/time -f "%e %M" -o "$tmp/time" "$@" >/dev/null 2>"$tmp/err" || { cat "$tmp/err" >&2; exit 1; }
  awk '{printf "%.2f %.0f", $1, $2 / 1024}' "$tmp/time"
}
echo "| vertices | splinemesh encode s / MB | decode s / MB | bpv | draco_encoder s / MB | draco_decoder s / MB | bpv | decode ratio |"
echo "|---|---|---|---|---|---|---|---|"
for k in $splits; do
  "$build/bench/splinemesh_bench" subdivide "$mesh" "$tmp/in.ply" --split "$k" > "$tmp/info"
  v=$(awk '{print $2}' "$tmp/info")
  read -r es em <<< "$(run "$build/converter/splinemesh" encode "$tmp/in.ply" "$tmp/out.glb" --mode bspline --bpv 3 -q)"
  read -r ds dm <<< "$(run "$build/converter/splinemesh" decode "$tmp/out.glb" "$tmp/dec.ply" -q)"
  read -r xs xm <<< "$(run draco_encoder -i "$tmp/in.ply" -o "$tmp/out.drc" -cl 10 -qp 11)"
  read -r ys ym <<< "$(run draco_decoder -i "$tmp/out.drc" -o "$tmp/dracodec.ply")"
  ours_bpv=$(awk -v b="$(stat -c %s "$tmp/out.glb")" -v v="$v" 'BEGIN {printf "%.2f", 8 * b / v}')
  draco_bpv=$(awk -v b="$(stat -c %s "$tmp/out.drc")" -v v="$v" 'BEGIN {printf "%.2f", 8 * b / v}')
  ratio=$(awk -v a="$ds" -v b="$ys" 'BEGIN {printf "%.2f", (b > 0 ? a / b : 0)}')
  echo "| $v | $es / $em | $ds / $dm | $ours_bpv | $xs / $xm | $ys / $ym | $draco_bpv | $ratio |"
done
