#!/bin/bash
# Each online stage's input (docs/deploy.md, "Sharded stages"): 2 captures x 20 sessions -> one
# `aspace proxy`; per round one unsharded stage for 8 s, then stages 1/2 and 2/2 together for 8 s.
# Usage: bench/tools/shard_input.sh [BUILD_DIR] (default build). Ports 7811-7835 on loopback.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
A=${1:-$root/build}/cli/aspace
K=$root/data/amc/cmu
work=$(mktemp -d)
trap 'kill -TERM $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT
"$A" evaluate "$K/35_01.amc" --json --save-model "$work/m07.aspace" --train "$K"/07_0{1..9}.amc "$K"/07_1{0,1}.amc >/dev/null 2>&1
a=(); s=(); for i in $(seq -w 0 39); do a+=("$K/35_01.amc"); s+=(--session "walker-$i"); done
"$A" capture "${a[@]:0:20}" "${s[@]:0:40}" --publish 7811 --loop --quiet &
"$A" capture "${a[@]:20:20}" "${s[@]:40:40}" --publish 7813 --loop --quiet &
"$A" proxy --from 7811 7813 --publish 7821 --quiet &
sleep 1
summary() {
  tail -n1 "$work/$1.err" | sed 's/^online: //' | /usr/bin/python3 -c "import json,sys; j=json.load(sys.stdin); print('$1', 'sessions', j['sessions'], 'frames_received', j['frames_received'], 'per_s', round(j['frames_received']/8, 1), 'other_shard', j['frames_other_shard'], 'lost', j['frames_lost'])"
}
for round in 1 2; do
  "$A" online --model "$work/m07.aspace" --frames 7821 --publish 7831 --seconds 8 2>"$work/one.err"
  "$A" online --model "$work/m07.aspace" --frames 7821 --publish 7833 --shard 1/2 --seconds 8 2>"$work/s1.err" & o1=$!
  "$A" online --model "$work/m07.aspace" --frames 7821 --publish 7835 --shard 2/2 --seconds 8 2>"$work/s2.err" & o2=$!
  wait $o1 $o2
  for f in one s1 s2; do echo -n "round $round "; summary $f; done
done
