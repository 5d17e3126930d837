#!/bin/bash
# Sharded stages against one stage, same proxy, same run (docs/deploy.md, "Sharded stages:
# capacity"): BM_ShardedCapacity/N/1 (one stage, N sessions) and /N/2 (two stages, 2N sessions),
# interleaved ROUNDS times; per N the p99 of each and their ratio, drops and losses, load average.
# Usage: bench/tools/sharded_capacity.sh [ROUNDS] [N...]   (default 2 rounds, N = 250 500 1000)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
B=${BUILD:-$root/build}/bench/bench_online
rounds=${1:-2}; shift || true
sizes=("${@:-250 500 1000}"); sizes=(${sizes[@]})
out=$(mktemp); trap 'rm -f "$out"' EXIT
echo "== start $(date -u +%T) load $(cut -d' ' -f1-3 /proc/loadavg)"
for round in $(seq "$rounds"); do
  for n in "${sizes[@]}"; do
    for k in 1 2; do
      "$B" --benchmark_filter="BM_ShardedCapacity/$n/$k/" --benchmark_format=json 2>/dev/null |
        /usr/bin/python3 -c "import json,sys; [print(json.dumps(b)) for b in json.load(sys.stdin)['benchmarks']]" >> "$out"
    done
  done
done
echo "== end $(date -u +%T) load $(cut -d' ' -f1-3 /proc/loadavg)"
/usr/bin/python3 - "$out" <<'PY'
import json, sys, collections
runs = collections.defaultdict(list)
for line in open(sys.argv[1]):
    b = json.loads(line)
    n, k = b['name'].split('/')[1:3]
    runs[(int(n), int(k))].append(b)
print("per stage | stages | sessions | p99 ms (each round) | p50 ms | drops | lost (stage, proxy) | sender late p99 ms | stage CPU us/frame | stage cores | proxy cores | ok")
for (n, k), bs in sorted(runs.items()):
    f = lambda key: " / ".join(f"{b[key]/1000:.1f}" for b in bs)
    g = lambda key: " / ".join(f"{b[key]:.0f}" for b in bs)
    h = lambda key: " / ".join(f"{b[key]:.2f}" for b in bs)
    print(f"{n} | {k} | {bs[0]['sessions']:.0f} | {f('p99_us')} | {f('p50_us')} | {g('drops')} | "
          f"{g('stage_in_lost')}, {g('proxy_upstream_lost')} | {f('send_late_p99_us')} | {h('stage_cpu_us_per_frame')} | {h('stage_cores')} | {h('proxy_cores')} | {g('ok')}")
for n in sorted({n for n, _ in runs}):
    if (n, 1) in runs and (n, 2) in runs:
        r = [b2['p99_us'] / b1['p99_us'] for b1, b2 in zip(runs[(n, 1)], runs[(n, 2)])]
        print(f"ratio p99 (2 stages x {n}) / (1 stage x {n}), per round: " + " / ".join(f"{x:.2f}" for x in r))
        c = [b2['stage_cpu_us_per_frame'] / b1['stage_cpu_us_per_frame'] for b1, b2 in zip(runs[(n, 1)], runs[(n, 2)])]
        print(f"ratio stage CPU per frame (2 stages x {n}) / (1 stage x {n}), per round: " + " / ".join(f"{x:.2f}" for x in c))
PY
