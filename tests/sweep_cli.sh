#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# pelletdem sweep and calibrate as a user runs them.
#   sweep_cli.sh <pelletdem binary> <source dir> <work dir> [mpirun]
# With mpirun: the MPI sweep (2 ranks) must give the --jobs 2 table.
set -euo pipefail
if [[ $# -lt 3 ]]; then
  echo "usage: $0 <pelletdem binary> <source dir> <work dir> [mpirun]" >&2
  exit 64
fi
pelletdem=$1
src=$2
work=$3
mpirun=${4:-}
fixtures=$src/tests/fixtures/sweep
fail() {
  echo "sweep_cli: FAILED: $*" >&2
  exit 1
}
rm -rf "$work"
mkdir -p "$work"

# Compare two sweep.csv files on every column but the wall time.
same_table() {
  python3 - "$1" "$2" <<'EOF'
import csv, sys
def rows(p):
    r = list(csv.DictReader(open(p)))
    for row in r:
        row.pop("wall_time_s")
    return r
a, b = rows(sys.argv[1]), rows(sys.argv[2])
if a != b:
    print(f"tables differ:\n{a}\n{b}", file=sys.stderr)
    sys.exit(1)
EOF
}

if [[ -n $mpirun ]]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
  "$pelletdem" sweep "$fixtures/small_pellet_sweep.json" --out "$work/jobs" --jobs 2 --quiet ||
    fail "sweep --jobs 2 exited with $?"
  # Open MPI leaks at MPI_Finalize (its own and its dlclosed components'): a sanitizer build
  # checks everything else of the ranks, not those leaks.
  export ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0
  timeout 300 "$mpirun" --oversubscribe -x ASAN_OPTIONS -n 2 "$pelletdem" sweep "$fixtures/small_pellet_sweep.json" \
    --out "$work/mpi" --quiet >"$work/mpi.log" 2>&1 || fail "mpirun sweep exited with $?: $(tail -5 "$work/mpi.log")"
  same_table "$work/jobs/sweep.csv" "$work/mpi/sweep.csv" || fail "the MPI sweep differs from --jobs 2"
  echo "sweep_cli: MPI sweep (2 ranks) equals the --jobs 2 sweep"
  exit 0
fi

# (a) A 4-run sweep: every run finishes, with its KPIs, and the strength factor raises σ_f.
"$pelletdem" sweep "$fixtures/small_pellet_sweep.json" --out "$work/sweep" --jobs 2 >"$work/sweep.log" 2>&1 ||
  fail "sweep exited with $?: $(tail -5 "$work/sweep.log")"
python3 - "$work/sweep/sweep.csv" <<'EOF' || fail "sweep.csv check"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 4, len(rows)
assert all(r["status"] == "failure" for r in rows), [r["status"] for r in rows]
assert [r["seed"] for r in rows] == ["1", "2", "1", "2"]
mean = lambda f: sum(float(r["peak_stress_Pa"]) for r in rows if r["strength_factor"] == f) / 2
assert mean("2") > 1.3 * mean("1"), (mean("1"), mean("2"))
for r in rows:
    assert 0 < float(r["strain_at_peak"]) < 0.3 and float(r["youngs_modulus_Pa"]) > 0, r
EOF
grep -q "| 1 | 2 | – | 2 |" "$work/sweep/sweep.md" || fail "sweep.md has no row for point 1: $(cat "$work/sweep/sweep.md")"

# (b) Resumable: a second call reuses all four; with one run removed it runs that one only.
"$pelletdem" sweep "$fixtures/small_pellet_sweep.json" --out "$work/sweep" --jobs 2 >"$work/again.log" 2>&1 ||
  fail "second sweep exited with $?"
grep -q "4 finished earlier and reused, 0 to run" "$work/again.log" || fail "no reuse: $(cat "$work/again.log")"
cp "$work/sweep/sweep.csv" "$work/first.csv"
first_run=$(python3 -c 'import csv,sys; print(next(csv.DictReader(open(sys.argv[1])))["run"])' "$work/first.csv")
rm -rf "${work:?}/sweep/runs/$first_run"
"$pelletdem" sweep "$fixtures/small_pellet_sweep.json" --out "$work/sweep" --jobs 2 >"$work/resume.log" 2>&1 ||
  fail "resumed sweep exited with $?"
grep -q "3 finished earlier and reused, 1 to run" "$work/resume.log" || fail "resume: $(cat "$work/resume.log")"
same_table "$work/first.csv" "$work/sweep/sweep.csv" || fail "the resumed sweep differs"

# (c) Any run repeats alone from its scenario.json.
"$pelletdem" run "$work/sweep/runs/$first_run/scenario.json" --out "$work/alone" --quiet >/dev/null 2>&1 ||
  fail "the run's scenario.json does not run alone"
python3 - "$work/sweep/runs/$first_run/summary.json" "$work/alone/summary.json" <<'EOF' || fail "the repeated run differs"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
assert a["peak_stress_Pa"] == b["peak_stress_Pa"] and a["steps"] == b["steps"], (a["peak_stress_Pa"], b["peak_stress_Pa"])
EOF

# (c2) --reuse copies an earlier directory's identical finished runs instead of running them.
"$pelletdem" sweep "$fixtures/small_pellet_sweep.json" --out "$work/reused" --reuse "$work/sweep" \
  --jobs 2 >"$work/reuse.log" 2>&1 || fail "sweep --reuse exited with $?"
grep -q "reused 4 finished runs of earlier directories" "$work/reuse.log" || fail "reuse: $(cat "$work/reuse.log")"
grep -q "4 finished earlier and reused, 0 to run" "$work/reuse.log" || fail "reuse ran runs: $(cat "$work/reuse.log")"
same_table "$work/first.csv" "$work/reused/sweep.csv" || fail "the reused sweep differs"
set +e
"$pelletdem" sweep "$fixtures/small_pellet_sweep.json" --out "$work/reused2" --reuse "$work" >"$work/reuse_bad.log" 2>&1
rc=$?
set -e
[[ $rc -eq 2 ]] && grep -q -- "--reuse: '.*' is not a sweep or calibration directory" "$work/reuse_bad.log" ||
  fail "--reuse of a plain directory: exit $rc: $(cat "$work/reuse_bad.log")"

# (d) A bad sweep is refused before any run, naming the variant and pointer.
python3 - "$fixtures/small_pellet_sweep.json" "$work/bad_sweep.json" "$fixtures" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
d["base"] = sys.argv[3] + "/small_pellet_uniaxial.json"
d["parameters"][0]["values"] = [1.0, -1.0]
json.dump(d, open(sys.argv[2], "w"))
EOF
set +e
"$pelletdem" sweep "$work/bad_sweep.json" --out "$work/bad" >"$work/bad.log" 2>&1
rc=$?
set -e
[[ $rc -eq 2 ]] || fail "bad sweep: exit $rc, expected 2: $(cat "$work/bad.log")"
grep -q "/design (point 1): the scenario it makes is invalid" "$work/bad.log" || fail "bad sweep message: $(cat "$work/bad.log")"
[[ ! -e $work/bad ]] || fail "bad sweep created its directory"

# (e) A tiny calibration with a known optimum: the cubic block's modulus is (π E_b/4)·m/(m−1),
# so E = 300 MPa needs E_b = 4·300 MPa·5/(6π) = 318.31 MPa.
"$pelletdem" calibrate "$fixtures/block_calibration.json" --out "$work/cal" --jobs 2 >"$work/cal.log" 2>&1 ||
  fail "calibrate exited with $?: $(tail -5 "$work/cal.log")"
python3 - "$work/cal" <<'EOF' || fail "calibration result: $(cat "$work/cal/calibration.json")"
import csv, json, math, sys, os
d = sys.argv[1]
c = json.load(open(os.path.join(d, "calibration.json")))
eb = c["parameters"]["/bond/params/youngs_modulus"]
exact = 4 * 300e6 * 5 / (6 * math.pi)
print(f"calibrated E_b = {eb:.6g} Pa, analytic {exact:.6g} Pa, error {100 * abs(eb / exact - 1):.3f} %")
assert abs(eb / exact - 1) < 0.003, eb  # measured 0.05 %; the block's own E is exact to 0.06 %
# The overrides the runs were made with are part of the result, so it applies to the bases as is.
assert c["parameters"]["/bond/params/shared_normal_draw"] is True, c["parameters"]
assert c["every_kpi_within_1_sigma"] is True
assert abs(c["kpis"]["uniaxial"]["youngs_modulus"]["mean"] / 300e6 - 1) < 0.002
history = list(csv.DictReader(open(os.path.join(d, "history.csv"))))
assert len(history) == c["evaluations"] and history[0]["phase"] == "screening"
assert c["sensitivity"][0]["src"]["bond_E_Pa"] > 0.9  # E rises with E_b
assert os.path.getsize(os.path.join(d, "sensitivity.md")) > 100
EOF
# (f) Ctrl-C during a calibration stops it (exit 130) without a calibration.json that looks
# complete; run again with the same --out, it finishes from the reused runs.
"$pelletdem" calibrate "$fixtures/block_calibration.json" --out "$work/cal_int" --jobs 1 >"$work/cal_int.log" 2>&1 &
pid=$!
for _ in $(seq 1 600); do
  [[ $(ls -d "$work"/cal_int/runs/*/ 2>/dev/null | wc -l) -ge 2 ]] && break
  sleep 0.1
done
kill -INT $pid
set +e
wait $pid
rc=$?
set -e
[[ $rc -eq 130 ]] || fail "interrupted calibrate: exit $rc, expected 130: $(tail -5 "$work/cal_int.log")"
[[ ! -e $work/cal_int/calibration.json ]] || fail "interrupted calibrate wrote calibration.json"
grep -q "calibration interrupted by SIGINT" "$work/cal_int.log" || fail "no interruption message: $(tail -3 "$work/cal_int.log")"
"$pelletdem" calibrate "$fixtures/block_calibration.json" --out "$work/cal_int" --jobs 2 >"$work/cal_int2.log" 2>&1 ||
  fail "resumed calibrate exited with $?: $(tail -5 "$work/cal_int2.log")"
cmp <(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['parameters'])" "$work/cal/calibration.json") \
    <(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['parameters'])" "$work/cal_int/calibration.json") ||
  fail "the resumed calibration differs from the uninterrupted one"

# (g) stop_max_abs_z ends the optimiser at its first evaluation inside the band (|z| <= 1:
# E within 300 +- 15 MPa), from the start point without screening.
python3 - "$fixtures" "$work/band_calibration.json" <<'EOF'
import json, os, sys
c = json.load(open(os.path.join(sys.argv[1], "block_calibration.json")))
c["tests"]["uniaxial"] = os.path.join(sys.argv[1], "cubic_block_uniaxial.json")
c["screening"] = {"points": 0}
c["optimizer"]["stop_max_abs_z"] = 1.0
json.dump(c, open(sys.argv[2], "w"))
EOF
"$pelletdem" calibrate "$work/band_calibration.json" --out "$work/cal_band" --jobs 2 >"$work/cal_band.log" 2>&1 ||
  fail "calibrate with stop_max_abs_z exited with $?: $(tail -5 "$work/cal_band.log")"
python3 - "$work/cal_band" "$work/cal" <<'EOF' || fail "stop_max_abs_z result: $(cat "$work/cal_band/calibration.json")"
import csv, json, os, sys
c = json.load(open(os.path.join(sys.argv[1], "calibration.json")))
z = [float(r["max_abs_z"]) for r in csv.DictReader(open(os.path.join(sys.argv[1], "history.csv")))]
print(f"stop_max_abs_z: {len(z)} evaluations, max |z| {z}, stop: {c['optimizer_stop']}")
assert c["optimizer_stop"] == "every KPI mean within stop_max_abs_z sigma", c["optimizer_stop"]
assert z[-1] <= 1.0 and all(v > 1.0 for v in z[:-1]), z  # stopped at the first one inside
assert c["every_kpi_within_1_sigma"] is True
full = json.load(open(os.path.join(sys.argv[2], "calibration.json")))
assert len(z) < full["evaluations"], (len(z), full["evaluations"])
EOF

# (h) A start closer to a bound than the first step stays BOBYQA's first evaluation (BOBYQA
# itself would move it): start 1.2e8 Pa in [1e8, 1e9] on a log scale, 0.079 of the range from the bound.
python3 - "$fixtures" "$work/near_bound.json" <<'EOF'
import json, os, sys
c = json.load(open(os.path.join(sys.argv[1], "block_calibration.json")))
c["tests"]["uniaxial"] = os.path.join(sys.argv[1], "cubic_block_uniaxial.json")
c["screening"] = {"points": 0}
c["parameters"][0]["start"] = 1.2e8
# A second parameter, so that BOBYQA runs (with one, Subplex does, which keeps any start).
c["parameters"].append({"name": "cov", "pointer": "/bond/params/tensile_cov", "min": 0.1, "max": 0.5})
c["optimizer"]["max_evaluations"] = 1
json.dump(c, open(sys.argv[2], "w"))
EOF
"$pelletdem" calibrate "$work/near_bound.json" --out "$work/cal_near" --jobs 1 >"$work/cal_near.log" 2>&1 ||
  fail "calibrate with a start near a bound exited with $?: $(tail -5 "$work/cal_near.log")"
python3 - "$work/cal_near" <<'EOF' || fail "start near a bound: $(cat "$work/cal_near/history.csv")"
import csv, os, sys
rows = list(csv.DictReader(open(os.path.join(sys.argv[1], "history.csv"))))
assert abs(float(rows[0]["bond_E_Pa"]) / 1.2e8 - 1) < 1e-6, rows[0]["bond_E_Pa"]
EOF
grep -q "first step 0.0792 of the range, to keep the start" "$work/cal_near.log" ||
  fail "no first-step message: $(cat "$work/cal_near.log")"

echo "sweep_cli: all checks passed"
