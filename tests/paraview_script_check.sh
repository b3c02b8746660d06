#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# scripts/paraview_open_run.py opens a compression run and renders its last frame headless
# (pvbatch under xvfb-run). Skipped (77) where ParaView or Xvfb is not installed.
#   paraview_script_check.sh <pelletdem> <source dir> <work dir>
set -euo pipefail
pelletdem=$1
src=$2
work=$3
# python3-paraview and Debian's python3-vtk9 (the VTK reader test's) conflict: pvbatch without
# its Python module is ParaView not installed, for this check.
if ! command -v pvbatch >/dev/null || ! command -v xvfb-run >/dev/null ||
  ! /usr/bin/python3 -c "import paraview.simple" >/dev/null 2>&1; then
  echo "paraview_script_check: ParaView's pvbatch (with python3-paraview) or xvfb-run not installed: skipped"
  exit 77
fi
rm -rf "$work"
mkdir -p "$work"
python3 - "$src/tests/fixtures/sweep/small_pellet_uniaxial.json" "$work/run.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
d["output"] = {"vtk_frames": 4}
json.dump(d, open(sys.argv[2], "w"))
PY
"$pelletdem" run "$work/run.json" --out "$work/run" --quiet >/dev/null
# A busy machine can be slow to bring a virtual X server up: three tries.
for try in 1 2 3; do
  if xvfb-run -a pvbatch "$src/scripts/paraview_open_run.py" "$work/run" \
    --screenshot "$work/shot.png" >"$work/pvbatch.log" 2>&1; then
    break
  fi
  [[ $try -lt 3 ]] || { cat "$work/pvbatch.log"; exit 1; }
  sleep 2
done
grep -q "paraview_open_run: wrote" "$work/pvbatch.log" || { cat "$work/pvbatch.log"; exit 1; }
# A real picture: a PNG of some size (the spheres, bonds and plates drawn), not an empty frame.
[[ $(stat -c %s "$work/shot.png") -gt 10000 ]] || { echo "screenshot too small"; exit 1; }
echo "paraview_script_check: rendered $work/shot.png"
