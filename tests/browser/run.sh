#!/usr/bin/env bash
# Runs one browser-driven script (puppeteer-core + Debian's headless Chromium) for CTest:
#   run.sh BUILD_DIR SCRIPT.cjs [ARGS...]
# Installs the locked npm packages (package-lock.json) once per lock file, with `npm ci`, into a cache
# folder shared by every build of the machine ($XDG_CACHE_HOME or ~/.cache/aspace/browser-HASH; the
# build tree when there is no home). Without node, npm's registry or chromium the script is skipped (exit 77); under CI=true a
# skip is a failure, so CI always runs the browser tests.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=$1
shift
skip() {
  if [ "${CI:-}" = true ]; then
    echo "FAIL: $* (under CI=true the browser tests must run)" >&2
    exit 1
  fi
  echo "SKIP: $*" >&2
  exit 77
}
command -v node >/dev/null || skip "node is not installed (scripts/install-deps installs it)"
command -v npm >/dev/null || skip "npm is not installed (scripts/install-deps installs it)"
[ -x "${ASPACE_CHROMIUM:-/usr/bin/chromium}" ] || skip "chromium is not installed (scripts/install-deps installs Debian's chromium)"
hash=$(sha256sum "$here/package-lock.json" | cut -c1-16)
cache="${XDG_CACHE_HOME:-${HOME:+$HOME/.cache}}"
if [ -n "$cache" ] && mkdir -p "$cache/aspace" 2>/dev/null; then modules="$cache/aspace/browser-$hash"; else modules="$build/tests/browser"; fi
stamp="$modules/node_modules/.aspace-lock"
if ! cmp -s "$here/package-lock.json" "$stamp" 2>/dev/null; then
  mkdir -p "$modules"
  cp "$here/package.json" "$here/package-lock.json" "$modules/"
  # One install at a time (CTest may start several browser tests together).
  exec 9>"$modules/.npm-lock"
  flock 9
  if ! cmp -s "$here/package-lock.json" "$stamp" 2>/dev/null; then
    (cd "$modules" && npm ci --no-audit --no-fund --ignore-scripts --loglevel=error >&2) || skip "npm ci failed (is the npm registry reachable?)"
    cp "$here/package-lock.json" "$stamp"
  fi
  flock -u 9
fi
export ASPACE_NODE_MODULES="$modules/node_modules"
exec node "$@"
