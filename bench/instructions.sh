#!/usr/bin/env bash
# Instructions per call of the hot paths, a baseline build beside this one, under valgrind's callgrind:
# a count that does not move with the machine's load (the shared 2-core machines make wall and even CPU
# time ratios wander by 10-40 %). Usage: bench/instructions.sh BASE_BUILD_DIR [NEW_BUILD_DIR]
# Prints one line per hot path: baseline Ir/call, new Ir/call, ratio new/base.
set -euo pipefail
base=${1:?usage: bench/instructions.sh BASE_BUILD_DIR [NEW_BUILD_DIR]}
new=${2:-$(dirname "$0")/../build}
per_call=$(dirname "$0")/tools/callgrind_per_call.py
command -v valgrind >/dev/null || { echo "error: valgrind is not installed (apt-get install valgrind)" >&2; exit 2; }
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
# binary | benchmark filter | function whose inclusive cost per call is compared
cases=(
  "bench_online|BM_SessionTrackerFrame$|SessionTracker::process("
  "bench_c3d_read|BM_C3dReader_FromMemory$|C3dReader::read("
)
printf '%-28s %14s %14s %8s\n' "function" "base Ir/call" "new Ir/call" "ratio"
for c in "${cases[@]}"; do
  IFS='|' read -r bin filter fn <<< "$c"
  ir=()
  for b in "$base" "$new"; do
    out="$work/$(basename "$b").$bin.cg"
    valgrind --tool=callgrind --callgrind-out-file="$out" "$b/bench/$bin" --benchmark_filter="$filter" \
      --benchmark_min_time=1 > /dev/null 2>&1
    ir+=("$(python3 "$per_call" "$out" "$fn" | sed -E 's/.* ([0-9]+) Ir per call/\1/')")
  done
  printf '%-28s %14s %14s %8.4f\n' "${fn%(}" "${ir[0]}" "${ir[1]}" "$(echo "${ir[1]} / ${ir[0]}" | bc -l)"
done
