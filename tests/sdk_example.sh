#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The plugin SDK end to end: install pelletdem into a prefix, build the out-of-tree example
# plugin (examples/plugin_linear_brittle) against it with find_package(pelletdem), install
# the plugin into a directory on PELLETDEM_PLUGIN_PATH, and run a scenario that names it.
# Usage: sdk_example.sh <build dir> <source dir> <work dir>
set -euo pipefail
build=$1 src=$2 work=$3
fail() { echo "sdk_example: FAILED: $*" >&2; exit 1; }
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" >"$work/install.log" 2>&1 || fail "cmake --install: $(tail -5 "$work/install.log")"
cmake -S "$src/examples/plugin_linear_brittle" -B "$work/example-build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" >"$work/configure.log" 2>&1 || fail "configure: $(tail -20 "$work/configure.log")"
cmake --build "$work/example-build" -j2 >"$work/build.log" 2>&1 || fail "build: $(tail -20 "$work/build.log")"
cmake --install "$work/example-build" --prefix "$work/my_plugins" >>"$work/build.log" 2>&1 || fail "plugin install"
[[ -f $work/my_plugins/liblinear_brittle.so ]] || fail "plugin library not installed"
[[ -f $work/my_plugins/share/pelletdem/schemas/plugins/linear_brittle.schema.json ]] || fail "plugin schema not installed"
for p in hertz_mindlin timoshenko_beam parallel_bond plane lattice cylinder_packing; do
  [[ -f $work/prefix/lib/pelletdem/plugins/libpelletdem_$p.so ]] || fail "built-in plugin $p not installed"
done
[[ -f $work/prefix/share/pelletdem/schemas/plugins/timoshenko_beam.schema.json ]] || fail "built-in schema not installed"
! ls $work/prefix/lib/pelletdem/plugins | grep -q fixture || fail "a test fixture was installed"
export PELLETDEM_PLUGIN_PATH="$work/my_plugins"
"$work/prefix/bin/pelletdem" plugins >"$work/plugins.txt"
grep -q "linear_brittle" "$work/plugins.txt" || fail "installed pelletdem does not list linear_brittle: $(cat "$work/plugins.txt")"
grep -q "timoshenko_beam" "$work/plugins.txt" || fail "installed pelletdem lost its built-in plugins"
"$work/prefix/bin/pelletdem" run "$src/examples/plugin_linear_brittle/scenario.json" --out "$work/run" --quiet >"$work/run.log" 2>&1 ||
  fail "run: $(cat "$work/run.log")"
python3 - "$work/run/summary.json" <<'PY' || fail "summary: $(cat "$work/run/summary.json")"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["status"] == "completed", s["status"]
assert s["bonds"]["model"] == "linear_brittle"
assert s["bonds"]["bonds_initial"] == 9
assert s["bonds"]["bonds_broken"] >= 1, s["bonds"]["bonds_broken"]
assert s["bonds_broken_by_mode"]["tension"] >= 1
PY
echo "sdk_example: all checks passed"
