#!/usr/bin/env bash
# The failure-criterion and numerical-honesty studies of docs/calibration.md (sections 3 and 4):
# twelve sweeps in scenarios/studies/ at the calibrated TMW 961 parameters, into out/studies/.
# Usage: scripts/run_tmw_961_studies.sh [PELLETDEM] [JOBS]
# (about 2.5 h on 2 cores at the contact-limited time step)
# Runs are named by the hash of their scenario, so an identical run of an earlier sweep (the
# default-option, dt×1 runs of seeds 1-3) is copied (--reuse) instead of run again; a rerun
# resumes.
set -euo pipefail
cd "$(dirname "$0")/.."
pelletdem=${1:-build/bin/pelletdem}
jobs=${2:-$(nproc)}
out=out/studies
mkdir -p "$out"
done_dirs=()
for sweep in timestep_uniaxial timestep_diametrical strength_front_uniaxial \
             strength_front_diametrical probes_uniaxial probes_diametrical criteria_uniaxial \
             criteria_diametrical best_uniaxial best_diametrical spread_uniaxial \
             spread_diametrical; do
  dir=$out/tmw_961_$sweep
  reuse=()
  for d in "${done_dirs[@]}"; do reuse+=(--reuse "$d"); done
  "$pelletdem" sweep "scenarios/studies/tmw_961_$sweep.json" --out "$dir" --jobs "$jobs" --quiet \
    "${reuse[@]}"
  done_dirs+=("$dir")
done
python3 scripts/collect_studies.py
