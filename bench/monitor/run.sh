#!/usr/bin/env bash
# Monitor benchmarks (bench/monitor/bench_monitor.cjs): bench/monitor/run.sh cpu|page|scale [ARGS...]
# Uses the default build (./scripts/build default) and the locked puppeteer-core of tests/browser.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
export ASPACE_BINARY="${ASPACE_BINARY:-$root/build/cli/aspace}" ASPACE_DATA_DIR="$root/data"
exec "$root/tests/browser/run.sh" "$root/build" "$root/bench/monitor/bench_monitor.cjs" "$@"
