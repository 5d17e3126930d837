#!/usr/bin/env bash
# Installs the build with `cmake --install BUILD --prefix /usr` into a fresh DESTDIR and runs what was
# installed from there, with ASPACE_DATA_DIR unset: the binary, the bundled data it finds next to
# itself, the Python modules. Fails on anything missing or wrong.
#   install_test.sh CMAKE BUILD_DIR VERSION PYTHON
set -euo pipefail
cmake=$1 build=$2 version=$3 python=$4
unset ASPACE_DATA_DIR PYTHONPATH
root=$(mktemp -d "${TMPDIR:-/tmp}/aspace-install-test.XXXXXX")
trap 'rm -rf "$root"' EXIT
fail() { echo "install test: FAIL: $*" >&2; exit 1; }
cd "$root"  # nothing of the build or source tree on the Python path or in the working folder

log=$(DESTDIR="$root/dest" "$cmake" --install "$build" --prefix /usr 2>&1) || { echo "$log"; fail "cmake --install"; }
usr=$root/dest/usr
aspace=$usr/bin/aspace
[ -x "$aspace" ] || fail "no executable $aspace"
for f in share/aspace/data/SOURCES.md share/aspace/data/amc/cmu/07.asf share/aspace/data/amc/cmu/02_02.amc \
         share/aspace/data/amc/cmu/35_16.amc share/aspace/proto/aspace/wire.proto share/aspace/proto/aspace/common.proto \
         share/aspace/proto/aspace/model.proto share/doc/aspace/README.md share/doc/aspace/docs/wire.md \
         share/doc/aspace/data/SOURCES.md; do
  [ -f "$usr/$f" ] || fail "not installed: /usr/$f"
done
# Only the command and its files: no tests, benchmarks, fuzzers or static libraries.
extra=$(cd "$root/dest" && find . -type f \( -name '*.a' -o -name 'test_*' -o -name 'bench_*' -o -name 'fuzz_*' \) )
[ -z "$extra" ] || fail "installed what should not be: $extra"
[ "$(ls "$usr/bin")" = aspace ] || fail "bin/ holds more than aspace: $(ls "$usr/bin")"

out=$("$aspace" --version) || fail "aspace --version exited $?"
[ "$out" = "aspace $version" ] || fail "aspace --version printed '$out', expected 'aspace $version'"

# A real command on the installed data: CMU 07_01 is 316 frames at 120 Hz (data/SOURCES.md).
amc=$usr/share/aspace/data/amc/cmu/07_01.amc
json=$("$aspace" inspect "$amc" --json) || fail "aspace inspect $amc exited $?"
"$python" - "$json" <<'PY' || fail "aspace inspect --json of the installed 07_01.amc: $json"
import json, sys
j = json.loads(sys.argv[1])
assert j["format"] == "amc", j["format"]
assert j["frames"] == 316, j["frames"]
assert j["rate_hz"] == 120.0, j["rate_hz"]
assert j["marker_set"] == "cmu-asf", j["marker_set"]
PY

# The installed binary finds its data next to itself (not in the source tree it was built from) ...
demo_data() {  # the default of `aspace demo --data`, from its help ("--data TEXT=DIR")
  local help
  help=$("$aspace" demo --help) || fail "aspace demo --help exited $?"
  sed -n 's/^ *--data TEXT=\([^ ]*\).*/\1/p' <<<"$help"
}
found=$(demo_data)
[ "$found" = "$usr/share/aspace/data" ] || fail "demo's default --data is '$found', not $usr/share/aspace/data"
# ... and ASPACE_DATA_DIR overrides that.
found=$(ASPACE_DATA_DIR="$root/elsewhere" demo_data)
[ "$found" = "$root/elsewhere" ] || fail "with ASPACE_DATA_DIR=$root/elsewhere demo's default --data is '$found'"

# The Python modules: PYTHONPATH=<prefix>/share/aspace/python, then `from aspace import wire_pb2`.
PYTHONPATH=$usr/share/aspace/python "$python" - "$usr/share/aspace/python/aspace/" <<'PY' || fail "from aspace import wire_pb2"
import sys
from aspace import wire_pb2, model_pb2
assert wire_pb2.__file__.startswith(sys.argv[1]), wire_pb2.__file__
assert model_pb2.__file__.startswith(sys.argv[1]), model_pb2.__file__
info = wire_pb2.SessionInfo(session="s1")
assert wire_pb2.SessionInfo.FromString(info.SerializeToString()).session == "s1"
PY
echo "install test: installed to $root/dest/usr and ran from there: --version, inspect, data lookup, Python modules"
