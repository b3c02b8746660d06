#!/usr/bin/env bash
# The 2202-packing studies of docs/calibration.md (sections 3 and 4) at the calibrated TMW 961
# parameters: five strength seeds per test, then two failure-criterion options with two seeds.
# Usage: scripts/run_tmw_2202_studies.sh [PELLETDEM] [JOBS]
# (about 1.5 h on 2 cores; a rerun resumes, the criteria sweeps reuse the spread's runs)
set -euo pipefail
cd "$(dirname "$0")/.."
pelletdem=${1:-build/bin/pelletdem}
jobs=${2:-$(nproc)}
out=out/studies
mkdir -p "$out"
for sweep in spread_uniaxial spread_diametrical criteria_uniaxial criteria_diametrical; do
  "$pelletdem" sweep "scenarios/studies/tmw_2202_$sweep.json" --out "$out/tmw_2202_$sweep" \
    --jobs "$jobs" --quiet
done
python3 scripts/collect_studies.py
