#!/bin/bash
# Capacity side by side (docs/capacity.md §4c): a baseline bench_online (OLD, built from an earlier
# commit, kept next to its own cli/aspace as ../cli/aspace) and this build's, interleaved so both
# see the same machine. Usage: OLD=/path/to/old/bench/bench_online bench/compare_capacity.sh [pairs]
# Real-time rows need root or CAP_SYS_NICE (chrt, and the stage's own SCHED_FIFO with R = 10).
set -u
cd "$(dirname "$0")/.."
OLD=${OLD:?set OLD to a baseline bench_online}
NEW=./build/bench/bench_online
PAIRS=${1:-8}
F='--benchmark_counters_tabular=true'
echo "== start $(date +%T) $(uptime)"
for i in $(seq "$PAIRS"); do
  echo "-- ordinary scheduling, pair $i $(date +%T)"
  $OLD --benchmark_filter='BM_Capacity/2000/32/1/0' $F 2>&1 | grep -E "^BM_" | sed 's/^/old /'
  $NEW --benchmark_filter='BM_Capacity/2000/64/1/0/1000/0' $F 2>&1 | grep -E "^BM_" | sed 's/^/new /'
done
for i in 1 2 3; do
  echo "-- real-time, round $i $(date +%T)"
  chrt -f 10 $OLD --benchmark_filter='BM_Capacity/2000/32/1/0/' $F 2>&1 | grep -E "^BM_" | sed 's/^/old-chrt /'
  chrt -f 10 $NEW --benchmark_filter='BM_Capacity/2000/64/1/0/1000/0' $F 2>&1 | grep -E "^BM_" | sed 's/^/new-chrt /'
  $NEW --benchmark_filter='BM_Capacity/(2000|2500|3000|3500)/64/1/0/1000/10' $F 2>&1 | grep -E "^BM_" | sed 's/^/new-R /'
done
echo "== end $(date +%T) $(uptime)"
