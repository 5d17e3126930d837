#!/bin/bash
# One benchmark filter, two builds, interleaved so both see the same machine: the ratio of a change
# against the binary before it (each build's bench_online starts its own ../cli/aspace processes).
#   OLD=/path/to/old/build NEW=build bench/compare_builds.sh BINARY FILTER [PAIRS]
#   e.g. OLD=/work/base/build bench/compare_builds.sh bench_online 'BM_Capacity/1000/64/1/0/1000/0/' 6
set -u
cd "$(dirname "$0")/.."
OLD=${OLD:?set OLD to a baseline build folder}
NEW=${NEW:-build}
BIN=${1:?benchmark binary, e.g. bench_online}
FILTER=${2:?benchmark filter}
PAIRS=${3:-6}
F='--benchmark_counters_tabular=true'
echo "== start $(date +%T) $(uptime)"
for i in $(seq "$PAIRS"); do
  "$OLD/bench/$BIN" --benchmark_filter="$FILTER" $F 2>&1 | grep -E "^BM_|^Benchmark" | sed 's/^/old /'
  "$NEW/bench/$BIN" --benchmark_filter="$FILTER" $F 2>&1 | grep -E "^BM_|^Benchmark" | sed 's/^/new /'
done
echo "== end $(date +%T) $(uptime)"
