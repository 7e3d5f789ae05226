#!/usr/bin/env bash
# Runs every fuzzer of a SPLINEMESH_FUZZ build for a fixed time on its seed
# corpus (scripts/make-fuzz-corpus.sh) and prints each one's executions per
# second and coverage; fails if any finds a crash, a hang (-timeout), an
# out-of-memory or a sanitizer report (the reproducer is left in
# BUILD_DIR/fuzz-findings/; inputs slower than 10 s are left there too, as
# slow-unit files, and counted).
#
#   scripts/run-fuzzers.sh BUILD_DIR CORPUS_DIR SECONDS [TARGET ...]
set -euo pipefail
BUILD=${1:?usage: scripts/run-fuzzers.sh BUILD_DIR CORPUS_DIR SECONDS [TARGET ...]}
CORPUS=${2:?}
SECONDS_PER=${3:?}
shift 3
TARGETS=("$@")
[ ${#TARGETS[@]} -gt 0 ] || TARGETS=(decode inspect validate gltf_reader mesh_readers)
DICT_DIR="$(cd "$(dirname "$0")/../fuzz" && pwd)"
FINDINGS="$BUILD/fuzz-findings"
mkdir -p "$FINDINGS"
status=0
passed=0
failed=0
for t in "${TARGETS[@]}"; do
  dict="$DICT_DIR/stream.dict"
  case "$t" in validate|gltf_reader) dict="$DICT_DIR/gltf.dict" ;; mesh_readers) dict="" ;; esac
  work="$BUILD/fuzz-work/$t"
  mkdir -p "$work"
  log="$BUILD/fuzz-$t.log"
  # A working corpus beside the seeds, so the seeds stay as generated.
  args=(-max_total_time="$SECONDS_PER" -timeout=20 -rss_limit_mb=4096 -max_len=262144
        -print_final_stats=1 -artifact_prefix="$FINDINGS/$t-")
  [ -n "$dict" ] && args+=(-dict="$dict")
  if ASAN_OPTIONS=detect_leaks=1 "$BUILD/fuzz/fuzz_$t" "${args[@]}" "$work" "$CORPUS/$t" > "$log" 2>&1; then
    result=ok
  else
    result=FAILED
    status=1
  fi
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || echo 0)
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || echo 0)
  slow=$(ls "$FINDINGS" 2>/dev/null | grep -c "^$t-slow-unit-" || true)
  echo "fuzz_$t: $result, ${SECONDS_PER} s, $execs runs, $rate exec/s, coverage $cov edges, $ft features, $slow slow units"
  if [ "$result" = FAILED ]; then tail -40 "$log"; failed=$((failed + 1)); else passed=$((passed + 1)); fi
done
echo "fuzz: $passed passed, $failed failed"
exit $status
