#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# End-to-end checks of the pelletdem command line, as a user runs it.
#   cli_end_to_end.sh <pelletdem binary> <source dir> <work dir>
set -euo pipefail

if [[ $# -ne 3 ]]; then
  echo "usage: $0 <pelletdem binary> <source dir> <work dir>" >&2
  exit 64
fi
pelletdem=$1
src=$2
work=$3

fail() {
  echo "cli_end_to_end: FAILED: $*" >&2
  exit 1
}

rm -rf "$work"
mkdir -p "$work"

# (a) The default scenario runs to completion and writes its outputs.
out=$work/default
"$pelletdem" run "$src/scenarios/default.json" --out "$out" --quiet >"$work/default.stdout" 2>"$work/default.stderr" ||
  fail "pelletdem run default.json exited with $? (stderr: $(cat "$work/default.stderr"))"
for f in summary.json forces.csv particles.pvd; do
  [[ -f $out/$f ]] || fail "$out/$f is missing"
done
shopt -s nullglob
vtp_files=("$out"/particles_*.vtp)
shopt -u nullglob
[[ ${#vtp_files[@]} -ge 1 ]] || fail "no particles_*.vtp in $out"

python3 - "$out/summary.json" <<'EOF' || fail "summary.json check"
import json, sys
s = json.load(open(sys.argv[1]))
errors = []
if s.get("status") != "completed":
    errors.append(f"status is {s.get('status')!r}, expected 'completed'")
if s.get("particles") != 64:
    errors.append(f"particles is {s.get('particles')!r}, expected 64")
if not isinstance(s.get("steps"), int) or s["steps"] <= 0:
    errors.append(f"steps is {s.get('steps')!r}, expected > 0")
for e in errors:
    print("summary.json:", e, file=sys.stderr)
sys.exit(1 if errors else 0)
EOF

# The spheres settle on the floor: the last force row carries their weight.
python3 - "$out/forces.csv" <<'EOF' || fail "forces.csv check"
import csv, math, sys
rows = list(csv.reader(open(sys.argv[1])))
header, data = rows[0], rows[1:]
if "floor_fz_N" not in header:
    print(f"forces.csv: no floor_fz_N column in header {header}", file=sys.stderr)
    sys.exit(1)
if len(data) <= 10:
    print(f"forces.csv: {len(data)} rows, expected more than 10", file=sys.stderr)
    sys.exit(1)
if any(len(r) != len(header) for r in data):
    print("forces.csv: a row has the wrong number of columns", file=sys.stderr)
    sys.exit(1)
col = header.index("floor_fz_N")
fz = float(data[-1][col])
m = 1304 * 4.0 / 3.0 * math.pi * (1e-3) ** 3
expected = -64 * m * 9.81
rel = abs(fz - expected) / abs(expected)
print(f"forces.csv: last floor_fz_N = {fz:.6g} N at t = {data[-1][0]} s, weight = {expected:.6g} N, "
      f"deviation {100 * rel:.2f} %")
if rel > 0.02:
    print("forces.csv: the last floor force is not within 2 % of the weight of the 64 spheres", file=sys.stderr)
    sys.exit(1)
EOF

python3 - "$out/particles.pvd" "${vtp_files[@]}" <<'EOF' || fail "VTK files are not well-formed XML"
import sys
import xml.etree.ElementTree as ET
for path in sys.argv[1:]:
    root = ET.parse(path).getroot()
    if root.tag != "VTKFile":
        print(f"{path}: root element is {root.tag}, expected VTKFile", file=sys.stderr)
        sys.exit(1)
EOF

# (b) A malformed scenario (restitution 2) is refused before any output exists.
python3 - "$src/scenarios/default.json" "$work/bad_restitution.json" <<'EOF' || fail "cannot write the malformed scenario"
import json, sys
doc = json.load(open(sys.argv[1]))
doc["interactions"][0]["restitution"] = 2
json.dump(doc, open(sys.argv[2], "w"), indent=2)
EOF
set +e
"$pelletdem" run "$work/bad_restitution.json" --out "$work/bad" --quiet >"$work/bad.stdout" 2>"$work/bad.stderr"
rc=$?
set -e
[[ $rc -eq 2 ]] || fail "malformed scenario: exit code $rc, expected 2 (stderr: $(cat "$work/bad.stderr"))"
grep -q "/interactions/0/restitution" "$work/bad.stderr" ||
  fail "malformed scenario: stderr does not name /interactions/0/restitution: $(cat "$work/bad.stderr")"
[[ ! -e $work/bad ]] || fail "malformed scenario: output directory $work/bad was created"

# (c) validate accepts the default scenario.
"$pelletdem" validate "$src/scenarios/default.json" >"$work/validate.stdout" 2>"$work/validate.stderr" ||
  fail "pelletdem validate default.json exited with $? (stderr: $(cat "$work/validate.stderr"))"

# (d) plugins lists the built-in plugins and prints their parameter schemas.
"$pelletdem" plugins >"$work/plugins.stdout" 2>"$work/plugins.stderr" || fail "pelletdem plugins exited with $?"
for name in hertz_mindlin plane lattice; do
  awk -v n="$name" '$2 == n { found = 1 } END { exit !found }' "$work/plugins.stdout" ||
    fail "pelletdem plugins does not list $name: $(cat "$work/plugins.stdout")"
done
"$pelletdem" plugins --schema hertz_mindlin >"$work/schema.json" 2>"$work/schema.stderr" ||
  fail "pelletdem plugins --schema hertz_mindlin exited with $?"
python3 -c 'import json, sys; s = json.load(open(sys.argv[1])); sys.exit(0 if isinstance(s, dict) and "properties" in s else 1)' \
  "$work/schema.json" || fail "pelletdem plugins --schema hertz_mindlin did not print a JSON schema"

# (e) analyze: a synthetic measured curve (linear at 300 MPa after a toe, peak 15 MPa, then a drop).
python3 - "$work/measured.csv" <<'EOF'
import math, sys
e, toe, length, area = 300e6, 0.004, 20e-3, math.pi * 3e-3 ** 2
with open(sys.argv[1], "w") as f:
    f.write("displacement_m,force_N\n")
    for k in range(0, 1301):
        eps = 0.07 * k / 1000
        if eps < toe:
            s = 0.5 * e * eps * eps / toe
        elif eps <= 0.055:
            s = min(0.5 * e * toe + e * (eps - toe), 15e6)
        else:
            s = 15e6 * math.exp(-40 * (eps - 0.055))
        f.write(f"{eps * length!r},{s * area!r}\n")
EOF
"$pelletdem" analyze --protocol uniaxial --diameter 6e-3 --length 20e-3 "$work/measured.csv" >"$work/analyze.stdout" 2>&1 ||
  fail "pelletdem analyze exited with $?: $(cat "$work/analyze.stdout")"
python3 - "$work/measured_kpis.json" <<'EOF' || fail "analyze KPIs wrong: $(cat "$work/measured_kpis.json")"
import json, sys
k = json.load(open(sys.argv[1]))
assert abs(k["peak_stress_Pa"] / 15e6 - 1) < 1e-6, k["peak_stress_Pa"]
assert abs(k["youngs_modulus_Pa"] / 300e6 - 1) < 1e-6, k["youngs_modulus_Pa"]
EOF
set +e
printf 'displacement_m,force_N\n0.001,abc\n' >"$work/broken.csv"
"$pelletdem" analyze --diameter 6e-3 --length 20e-3 "$work/broken.csv" >"$work/broken.stdout" 2>"$work/broken.stderr"
rc=$?
set -e
[[ $rc -eq 2 ]] || fail "analyze on a bad file: exit code $rc, expected 2"
grep -q "line 2" "$work/broken.stderr" || fail "analyze error does not name the line: $(cat "$work/broken.stderr")"
# analyze refuses what it cannot analyse, and assumes no specimen size.
analyze_refused() { # <label> <pattern> <csv text> [flags...]
  local label=$1 pattern=$2 text=$3
  shift 3
  printf '%b' "$text" >"$work/refuse.csv"
  set +e
  "$pelletdem" analyze "$@" "$work/refuse.csv" >"$work/refuse.stdout" 2>"$work/refuse.stderr"
  local rc=$?
  set -e
  [[ $rc -eq 2 ]] || fail "analyze $label: exit $rc, expected 2"
  grep -q -- "$pattern" "$work/refuse.stderr" || fail "analyze $label: $(cat "$work/refuse.stderr")"
}
rows=$(python3 -c 'print("".join(f"{k*1e-5},{k}\\n" for k in range(30)))')
analyze_refused "without --diameter" "--diameter: is required" "displacement_m,force_N\n$rows" --length 20e-3
analyze_refused "without --length" "--length: is required" "displacement_m,force_N\n$rows" --diameter 6e-3
analyze_refused "3 rows" "at least 10" "displacement_m,force_N\n0,0\n1e-5,1\n2e-5,2\n" --diameter 6e-3 --length 20e-3
analyze_refused "reversing" "decreases at data row" "displacement_m,force_N\n$rows\n1e-5,3\n" --diameter 6e-3 --length 20e-3
zeros=$(python3 -c 'print("".join(f"{k*1e-5},0\\n" for k in range(30)))')
analyze_refused "all zero" "never positive" "displacement_m,force_N\n$zeros" --diameter 6e-3 --length 20e-3
# A 3 mm pellet: the stress follows its own diameter (4x the 6 mm stress at the same force).
"$pelletdem" analyze --diameter 3e-3 --length 20e-3 "$work/measured.csv" --overwrite >/dev/null 2>&1 ||
  fail "analyze 3 mm"
python3 -c 'import json,sys; k=json.load(open(sys.argv[1])); assert abs(k["peak_stress_Pa"]/60e6-1) < 1e-6, k["peak_stress_Pa"]' \
  "$work/measured_kpis.json" || fail "analyze 3 mm: peak stress not 4x"


# (f) Outputs never harm the user's files.
expect_refused() { # <label> <pattern in stderr> <command...>
  local label=$1 pattern=$2
  shift 2
  set +e
  "$@" >"$work/refused.stdout" 2>"$work/refused.stderr"
  local rc=$?
  set -e
  [[ $rc -eq 2 ]] || fail "$label: exit code $rc, expected 2 (stderr: $(cat "$work/refused.stderr"))"
  grep -q -- "$pattern" "$work/refused.stderr" ||
    fail "$label: stderr does not say '$pattern': $(cat "$work/refused.stderr")"
}
before=$(sha256sum "$out/summary.json")
expect_refused "rerun without --overwrite" "--overwrite" \
  "$pelletdem" run "$src/scenarios/default.json" --out "$out" --quiet
[[ $(sha256sum "$out/summary.json") == "$before" ]] || fail "a refused rerun changed summary.json"
"$pelletdem" run "$src/scenarios/default.json" --out "$out" --quiet --overwrite >/dev/null 2>&1 ||
  fail "rerun with --overwrite failed"
mkdir -p "$work/user_dir"
for f in curve.csv summary.json notes.txt; do echo "user data $f" >"$work/user_dir/$f"; done
for flags in "" "--overwrite"; do
  # shellcheck disable=SC2086
  expect_refused "directory with the user's files ($flags)" "no pelletdem run wrote" \
    "$pelletdem" run "$src/scenarios/default.json" --out "$work/user_dir" --quiet $flags
  # shellcheck disable=SC2086
  (cd "$work/user_dir" && expect_refused "--out . ($flags)" "no pelletdem run wrote" \
    "$pelletdem" run "$src/scenarios/default.json" --out . --quiet $flags)
done
for f in curve.csv summary.json notes.txt; do
  [[ $(cat "$work/user_dir/$f") == "user data $f" ]] || fail "the user's $f was changed"
done
[[ $(find "$work/user_dir" -mindepth 1 | wc -l) -eq 3 ]] ||
  fail "files appeared in the user's directory: $(ls -A "$work/user_dir")"
mkdir -p "$work/names/a/b"
for name in '../../x' '..' '/tmp/pelletdem_abs' '.hidden' 'a/b'; do
  python3 -c 'import json, sys; d = json.load(open(sys.argv[1])); d["name"] = sys.argv[3]; json.dump(d, open(sys.argv[2], "w"))' \
    "$src/scenarios/default.json" "$work/names/bad.json" "$name"
  (cd "$work/names/a/b" && expect_refused "scenario name '$name'" "/name" \
    "$pelletdem" run "$work/names/bad.json" --quiet)
done
[[ ! -e $work/names/x && ! -e $work/names/a/b/out && ! -e /tmp/pelletdem_abs ]] ||
  fail "an unsafe scenario name created a directory"
printf '{"name": "../escape", "generator": {"model": "lattice", "params": {"counts": [2, 2, 2], "radius": 1e-3, "spacing": 2.5e-3}}}' >"$work/names/spec.json"
(cd "$work/names/a/b" && expect_refused "packing name '../escape'" "/name" \
  "$pelletdem" pack "$work/names/spec.json")
[[ ! -e $work/names/a/escape.csv ]] || fail "an unsafe packing name wrote outside the directory"

# (g) Ctrl-C and SIGTERM: the run stops after the current step, every CSV row is whole, the
# summary says "interrupted", and the exit code is 128 + the signal.
python3 - "$src/tests/fixtures/sweep/small_pellet_uniaxial.json" "$work/slow.json" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
d["name"] = "slow_pellet"
d["protocol"]["closing_speed"] = 0.0005
d["output"] = {"vtk_frames": 0, "force_samples": 100000}
json.dump(d, open(sys.argv[2], "w"))
EOF
# Waits until the run in $1 (process $2) has rows in every output (a wait on the files, not a
# fixed sleep: a busy machine is slower), at most 120 s.
wait_for_rows() {
  lines() { if [[ -f $1 ]]; then wc -l <"$1"; else echo 0; fi; }
  for _ in $(seq 1 1200); do
    (($(lines "$1/forces.csv") >= 3 && $(lines "$1/curve.csv") >= 3 &&
      $(lines "$1/breaks.csv") >= 2)) && return 0
    kill -0 "$2" 2>/dev/null || return 0
    sleep 0.1
  done
}
for sig in INT TERM; do
  "$pelletdem" run "$work/slow.json" --out "$work/sig_$sig" --quiet >"$work/sig_$sig.log" 2>&1 &
  pid=$!
  wait_for_rows "$work/sig_$sig" "$pid"
  kill -s "$sig" "$pid"
  set +e
  wait "$pid"
  rc=$?
  set -e
  expected=$([[ $sig == INT ]] && echo 130 || echo 143)
  [[ $rc -eq $expected ]] || fail "SIG$sig: exit code $rc, expected $expected ($(tail -3 "$work/sig_$sig.log"))"
  python3 - "$work/sig_$sig" "SIG$sig" <<'EOF' || fail "SIG$sig: outputs"
import csv, json, os, sys
d, sig = sys.argv[1], sys.argv[2]
s = json.load(open(os.path.join(d, "summary.json")))
assert s["status"] == "interrupted" and s["stop_reason"] == sig, (s["status"], s["stop_reason"])
assert s["interrupted"]["step"] == s["steps"] > 0
for name in ("forces.csv", "breaks.csv", "curve.csv"):
    rows = list(csv.reader(open(os.path.join(d, name))))
    assert len(rows) >= 2, (name, len(rows))
    assert all(len(r) == len(rows[0]) for r in rows), name
assert not os.path.exists(os.path.join(d, "summary.json.tmp"))
EOF
done

# (g2) Resume: a run stopped by SIGTERM, or killed outright after a periodic checkpoint, and
# continued with `run --resume DIR` ends with the state hash and every output file of the
# uninterrupted run.
python3 - "$src/tests/fixtures/sweep/small_pellet_uniaxial.json" "$work/medium.json" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
d["name"] = "medium_pellet"
d["protocol"]["closing_speed"] = 0.01
d["stop"] = {"max_wall_time": 3600}  # a wall-time stop would differ between two runs
d["output"] = {"vtk_frames": 3, "force_samples": 2000}
json.dump(d, open(sys.argv[2], "w"))
EOF
"$pelletdem" run "$work/medium.json" --out "$work/resume_straight" --quiet >/dev/null ||
  fail "resume: the straight run failed"
compare_resumed() {  # $1: resumed directory
  python3 - "$work/resume_straight" "$1" <<'EOF' || fail "resume: $1 differs from the straight run"
import json, os, sys
a, b = sys.argv[1], sys.argv[2]
sa, sb = (json.load(open(os.path.join(d, "summary.json"))) for d in (a, b))
assert sb["resumed_from_step"] and sb["resumed_from_step"] > 0, sb["resumed_from_step"]
assert sa["state_hash"] == sb["state_hash"], (sa["state_hash"], sb["state_hash"])
for k in ("status", "steps", "peak_stress_Pa", "strain_at_peak", "bonds_broken"):
    assert sa[k] == sb[k], (k, sa[k], sb[k])
for name in sorted(os.listdir(a)):
    # Figures are drawn from the compared CSVs; the gnuplot script names its directory.
    if name in ("summary.json", "progress.json", "pelletdem_run.manifest", "checkpoint.bin") or \
            name.endswith((".png", ".svg", ".gp")):
        continue
    assert open(os.path.join(a, name), "rb").read() == open(os.path.join(b, name), "rb").read(), name
EOF
}
"$pelletdem" run "$work/medium.json" --out "$work/resume_term" --quiet >/dev/null 2>&1 &
pid=$!
wait_for_rows "$work/resume_term" "$pid"
kill -s TERM "$pid"
set +e
wait "$pid"
rc=$?
set -e
[[ $rc -eq 143 ]] || fail "resume: the SIGTERM run exited $rc, expected 143"
[[ -f $work/resume_term/checkpoint.bin ]] || fail "resume: no checkpoint after SIGTERM"
"$pelletdem" run --resume "$work/resume_term" --quiet >"$work/resume_term.log" 2>&1 ||
  fail "resume after SIGTERM: $(tail -3 "$work/resume_term.log")"
compare_resumed "$work/resume_term"
"$pelletdem" run "$work/medium.json" --out "$work/resume_kill" --checkpoint-every 10000 --quiet \
  >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 1200); do
  [[ -f $work/resume_kill/checkpoint.bin ]] && break
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.1
done
kill -s KILL "$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
if [[ ! -f $work/resume_kill/summary.json ]]; then  # killed before the end, as intended
  "$pelletdem" run --resume "$work/resume_kill" --quiet >"$work/resume_kill.log" 2>&1 ||
    fail "resume after SIGKILL: $(tail -3 "$work/resume_kill.log")"
  compare_resumed "$work/resume_kill"
fi
# Refusals: a finished run, a scenario beside --resume, a malformed --checkpoint-every.
set +e
"$pelletdem" run --resume "$work/resume_straight" --quiet >"$work/resume_bad.log" 2>&1
rc_done=$?
"$pelletdem" run "$work/medium.json" --resume "$work/resume_term" >>"$work/resume_bad.log" 2>&1
rc_both=$?
"$pelletdem" run "$work/medium.json" --out "$work/resume_flag" --checkpoint-every 10x \
  >>"$work/resume_bad.log" 2>&1
rc_flag=$?
set -e
[[ $rc_done -eq 2 && $rc_both -eq 2 && $rc_flag -eq 2 ]] ||
  fail "resume refusals: exit codes $rc_done $rc_both $rc_flag, expected 2 ($(cat "$work/resume_bad.log"))"
grep -q "only an interrupted run can be resumed" "$work/resume_bad.log" || fail "resume: finished run"
grep -q -- "--checkpoint-every: expected a positive step count" "$work/resume_bad.log" ||
  fail "resume: --checkpoint-every message"

# (h) A write that fails (here: a file-size limit) stops the run with exit code 5, the file named,
# status io_error in the summary, and no temporary summary left behind.
set +e
(ulimit -f 8; trap '' XFSZ; exec "$pelletdem" run "$work/slow.json" --out "$work/io" --quiet) >"$work/io.log" 2>&1
rc=$?
set -e
[[ $rc -eq 5 ]] || fail "io error: exit code $rc, expected 5 ($(tail -3 "$work/io.log"))"
grep -q "cannot write .*forces.csv" "$work/io.log" || fail "io error does not name the file: $(cat "$work/io.log")"
python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); assert s["status"] == "io_error", s["status"]' \
  "$work/io/summary.json" || fail "io error: summary status"
[[ ! -e $work/io/summary.json.tmp ]] || fail "io error left summary.json.tmp"

# (i) No bond model under a compression protocol: the results print without bond lines.
python3 - "$src/tests/fixtures/sweep/cubic_block_uniaxial.json" "$work/nobond.json" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
d["bond"] = None
d["name"] = "no_bond"
json.dump(d, open(sys.argv[2], "w"))
EOF
"$pelletdem" run "$work/nobond.json" --out "$work/nobond" >"$work/nobond.log" 2>&1 ||
  fail "bond: null with a compression protocol exited with $?: $(tail -3 "$work/nobond.log")"
grep -q "Young's modulus" "$work/nobond.log" || fail "bond: null printed no KPIs"

# (j) The command line itself: --version, an unknown command, flag errors, empty names, compare
# and bench failures — each with its exit code.
"$pelletdem" --version | grep -qE "^pelletdem [0-9]+\.[0-9]+\.[0-9]+ \(commit [0-9a-f]{12}|unknown\)" ||
  fail "--version: $("$pelletdem" --version)"
python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); assert s["pelletdem_version"] and s["pelletdem_commit"]' \
  "$out/summary.json" || fail "summary.json has no version and commit"
expect_refused "unknown command" "unknown command 'frobnicate'" "$pelletdem" frobnicate
expect_refused "--threads 0" "not in range 1 to 1024" "$pelletdem" run "$src/scenarios/default.json" --threads 0
expect_refused "plugins --schema ''" "--schema: needs a plugin name" "$pelletdem" plugins --schema ''
expect_refused "bench --json into a missing directory" "does not exist" \
  "$pelletdem" bench --workloads b --steps 1 --repeats 1 --json "$work/no/such/dir/bench.json"
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); d["models"]=[]; json.dump(d,open(sys.argv[2],"w"))' \
  "$src/scenarios/comparison/fast.json" "$work/empty_suite.json"
set +e
"$pelletdem" compare "$work/empty_suite.json" --out "$work/empty_compare" >/dev/null 2>"$work/compare.stderr"
rc=$?
set -e
[[ $rc -eq 3 ]] || fail "compare on an empty suite: exit $rc, expected 3"
grep -q "ran no case" "$work/compare.stderr" || fail "compare on an empty suite: $(cat "$work/compare.stderr")"

# (k) A plugin path holding foreign libraries (the system's): none is loaded, the run completes
# and the process exits cleanly.
libdir=$(dirname "$(ldconfig -p | awk '/libz\.so\.1 / {print $NF; exit}')")
PELLETDEM_PLUGIN_PATH=$libdir "$pelletdem" run "$src/scenarios/default.json" --out "$work/foreign" --quiet \
  >"$work/foreign.log" 2>&1 || fail "run with PELLETDEM_PLUGIN_PATH=$libdir exited with $? ($(tail -2 "$work/foreign.log"))"

# (l) A result that is not a finite number (a 1e-300 m pellet diameter) is an error (exit 3,
# status unstable naming the KPI), never a null in a summary that looks complete.
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); d["protocol"]["pellet_diameter"]=1e-300; d["name"]="tiny"; json.dump(d,open(sys.argv[2],"w"))' \
  "$src/tests/fixtures/sweep/cubic_block_uniaxial.json" "$work/tiny.json"
set +e
"$pelletdem" run "$work/tiny.json" --out "$work/tiny" --quiet >/dev/null 2>&1
rc=$?
set -e
[[ $rc -eq 3 ]] || fail "non-finite KPI: exit $rc, expected 3"
python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); assert s["status"]=="unstable" and "peak_stress_Pa" in s["error"]["cause"], s.get("error")' \
  "$work/tiny/summary.json" || fail "non-finite KPI: summary"

# (m) Even a run killed outright (SIGKILL: no handler can run) leaves whole rows in every CSV,
# curve.csv included, and no summary that looks complete.
"$pelletdem" run "$work/slow.json" --out "$work/killed" --quiet >/dev/null 2>&1 &
pid=$!
wait_for_rows "$work/killed" "$pid"
kill -s KILL "$pid"
set +e
wait "$pid"
set -e
python3 - "$work/killed" <<'EOF' || fail "SIGKILL: outputs"
import csv, os, sys
d = sys.argv[1]
assert not os.path.exists(os.path.join(d, "summary.json"))
for name in ("forces.csv", "breaks.csv", "curve.csv"):
    text = open(os.path.join(d, name)).read()
    assert text.endswith("\n"), name
    rows = list(csv.reader(text.splitlines()))
    assert all(len(r) == len(rows[0]) for r in rows), name
assert sum(1 for _ in open(os.path.join(d, "curve.csv"))) >= 3, "curve.csv is not written as the run goes"
EOF

# (n) pack never replaces files unless asked, and refuses a directory as --out.
printf '{"name": "tiny_lattice", "generator": {"model": "lattice", "params": {"counts": [2, 2, 2], "radius": 1e-3, "spacing": 2.5e-3}}}' >"$work/lattice_spec.json"
"$pelletdem" pack "$work/lattice_spec.json" --out "$work/packs/tiny.csv" >/dev/null 2>&1 || fail "pack failed"
before=$(sha256sum "$work/packs/tiny.csv")
expect_refused "pack over an existing file" "exists; pass --overwrite" \
  "$pelletdem" pack "$work/lattice_spec.json" --out "$work/packs/tiny.csv"
[[ $(sha256sum "$work/packs/tiny.csv") == "$before" ]] || fail "a refused pack changed the file"
"$pelletdem" pack "$work/lattice_spec.json" --out "$work/packs/tiny.csv" --overwrite >/dev/null 2>&1 ||
  fail "pack --overwrite failed"
expect_refused "pack into a directory" "is a directory" "$pelletdem" pack "$work/lattice_spec.json" --out "$work/packs/"

# (o) validate runs the checks run runs: a scenario that nothing would stop is refused by both.
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); d["stop"]={"max_wall_time": 10}; json.dump(d,open(sys.argv[2],"w"))' \
  "$src/scenarios/default.json" "$work/no_stop.json"
expect_refused "validate without a stop" "/stop: needs end_time or max_steps" "$pelletdem" validate "$work/no_stop.json"
expect_refused "run without a stop" "/stop: needs end_time or max_steps" "$pelletdem" run "$work/no_stop.json" --out "$work/no_stop"

# (p) analyze and compare never replace a file unless asked.
before=$(sha256sum "$work/measured_kpis.json")
expect_refused "analyze over its earlier KPIs" "exists; pass --overwrite" \
  "$pelletdem" analyze --diameter 6e-3 --length 20e-3 "$work/measured.csv"
[[ $(sha256sum "$work/measured_kpis.json") == "$before" ]] || fail "a refused analyze changed the KPIs"
mkdir -p "$work/mine"
echo "my notes" >"$work/mine/comparison.md"
expect_refused "compare into a directory of user files" "--out" \
  "$pelletdem" compare "$src/scenarios/comparison/fast.json" --out "$work/mine" --overwrite
[[ $(cat "$work/mine/comparison.md") == "my notes" ]] || fail "compare replaced a user's comparison.md"

# (q) analyze-fragments recomputes a finished run's fragments from its VTK frames: the last frame
# gives exactly the summary's figures, --time an earlier state; --csv never replaces a file unless
# asked; a run without frames is refused with the reason.
frag=$work/fragments
"$pelletdem" run "$src/tests/fixtures/impact/impact_block.json" --out "$frag" --quiet >/dev/null ||
  fail "the impact block run failed"
[[ -f $frag/fragments.csv && -f $frag/impact.csv ]] || fail "impact run outputs missing"
"$pelletdem" analyze-fragments "$frag" >"$work/frag_end.json" || fail "analyze-fragments failed"
"$pelletdem" analyze-fragments "$frag" --time 0 --csv "$work/frag0.csv" >"$work/frag_0.json" ||
  fail "analyze-fragments --time 0 failed"
python3 - "$frag/summary.json" "$work/frag_end.json" "$work/frag_0.json" <<'EOF' || fail "analyze-fragments check"
import json, sys
summary = json.load(open(sys.argv[1]))["fragments"]
end, start = json.load(open(sys.argv[2])), json.load(open(sys.argv[3]))
errors = []
for key in ("count", "single_spheres", "largest_spheres", "largest_mass_fraction",
            "fines_mass_fraction", "damage_fraction", "largest_sieve_size_m", "fines_sieve_m"):
    if end[key] != summary[key]:
        errors.append(f"{key}: analyze-fragments {end[key]!r}, summary {summary[key]!r}")
if not summary["damage_fraction"] > 0:
    errors.append("the fixture run broke no bond")
if start["time_s"] != 0 or start["damage_fraction"] != 0 or start["count"] >= end["count"]:
    errors.append(f"the t = 0 frame: {start}")
if errors:
    print("\n".join(errors)); sys.exit(1)
EOF
[[ -f $work/frag0.csv ]] || fail "--csv wrote no file"
set +e
"$pelletdem" analyze-fragments "$frag" --csv "$work/frag0.csv" >/dev/null 2>"$work/frag.err"
code=$?
set -e
[[ $code -eq 2 ]] && grep -q -- "--overwrite" "$work/frag.err" || fail "an existing --csv was replaced (exit $code)"
"$pelletdem" analyze-fragments "$frag" --csv "$work/frag0.csv" --overwrite >/dev/null ||
  fail "--overwrite was refused"
set +e
"$pelletdem" analyze-fragments "$work/mine" >/dev/null 2>"$work/frag.err"
code=$?
set -e
[[ $code -eq 2 ]] && grep -q "no particles.pvd" "$work/frag.err" || fail "a directory without frames: exit $code"

# (r) Progress: a log line per report when stderr is not a terminal; --log-format json makes
# every log line (stdout) one JSON object; on a terminal (script(1) gives the run one) the report is
# one line redrawn in place with a bar, and its ETA says which bound it is of.
fixture=$src/tests/fixtures/sweep/small_pellet_uniaxial.json
"$pelletdem" run "$fixture" --out "$work/progress_json" --log-format json \
  >"$work/progress.json" 2>&1 || fail "run --log-format json"
python3 - "$work/progress.json" <<'EOF' || fail "--log-format json lines"
import json, sys
lines = open(sys.argv[1]).read().splitlines()
assert lines, "no log lines"
logged = [l for l in lines if l.startswith("{")]  # the results table follows on stdout
assert logged and lines[0].startswith("{"), lines[:3]
for line in logged:
    entry = json.loads(line)  # each log line whole JSON
    assert set(entry) == {"time", "level", "message"}, entry
    assert entry["time"].endswith("Z"), entry
assert any("particles" in json.loads(l)["message"] for l in logged)
EOF
set +e
"$pelletdem" run "$fixture" --out "$work/progress_bad" --log-format yaml >/dev/null 2>"$work/progress.err"
code=$?
set -e
[[ $code -eq 2 ]] && grep -q -- "--log-format" "$work/progress.err" || fail "--log-format yaml: exit $code"
if command -v script >/dev/null; then
  # The bar is redrawn every 2 s of wall time: the fixture at a fifth of its closing speed runs
  # about 10 s here (the fixture itself, 2 s, can end before the first redraw).
  python3 - "$fixture" "$work/tty.json" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
d["protocol"]["closing_speed"] /= 5
d["output"] = {"vtk_frames": 0}
json.dump(d, open(sys.argv[2], "w"))
EOF
  script -qec "$pelletdem run '$work/tty.json' --out '$work/progress_tty'" /dev/null \
    >"$work/progress.tty" 2>&1 || fail "run on a terminal"
  grep -q $'\r\\[#*-*\\] ' "$work/progress.tty" || fail "no progress bar redrawn in place on a terminal"
  grep -q "ETA at most [0-9?]* s\{0,1\} *(to max_strain 0.3;" "$work/progress.tty" ||
    fail "the ETA does not say which bound it is of"
fi

# (s) The same pellet in another code: export-lammps writes the spheres and the t = 0 bonds as a
# LAMMPS bpm/sphere data file; a scenario on that file with bonds_from_file forms the same bonds,
# and bench workload d runs it. The file is never replaced unless asked.
pellet=$src/tests/fixtures/sweep/small_pellet_uniaxial.json
"$pelletdem" export-lammps "$pellet" --out "$work/pellet.data" >"$work/export.out" ||
  fail "export-lammps exited with $?"
bonds=$(awk '$2 == "bonds" {print $1; exit}' "$work/pellet.data")
atoms=$(awk '$2 == "atoms" {print $1; exit}' "$work/pellet.data")
[[ $bonds -gt 100 && $atoms -gt 50 ]] || fail "export-lammps wrote $atoms atoms, $bonds bonds"
grep -q "^Atoms # bpm/sphere" "$work/pellet.data" || fail "no bpm/sphere Atoms section"
set +e
"$pelletdem" export-lammps "$pellet" --out "$work/pellet.data" >/dev/null 2>"$work/export.err"
code=$?
set -e
[[ $code -eq 2 ]] && grep -q -- "--out" "$work/export.err" || fail "export-lammps replaced a file"
python3 - "$pellet" "$work/pellet.data" "$work/reimported.json" <<'PY'
import json, sys
doc = json.load(open(sys.argv[1]))
doc["name"] = "reimported"
particles = {"material": doc["particles"]["material"],
             "file": {"path": sys.argv[2], "format": "lammps_data"}}
if "target_mass" in doc["particles"]:
    particles["target_mass"] = doc["particles"]["target_mass"]
doc["particles"] = particles
for key in ("contact_radius_multiplier", "target_coordination_number"):
    doc["bond"].pop(key, None)
doc["bond"]["bonds_from_file"] = True
json.dump(doc, open(sys.argv[3], "w"))
PY
"$pelletdem" run "$pellet" --out "$work/original" --quiet || fail "the original pellet"
"$pelletdem" run "$work/reimported.json" --out "$work/reimported" --quiet || fail "the reimported pellet"
python3 - "$work/original/summary.json" "$work/reimported/summary.json" "$bonds" <<'PY'
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
assert a["bonds_initial"] == b["bonds_initial"] == int(sys.argv[3]), (a["bonds_initial"], b["bonds_initial"])
assert a["particles"] == b["particles"]
# The same spheres and bonds: the same run, to rounding (the ids differ by one, the order not).
ra, rb = a["peak_stress_Pa"], b["peak_stress_Pa"]
assert abs(ra - rb) <= 1e-9 * abs(ra), (ra, rb)
PY
"$pelletdem" bench --workloads d --packing "$work/pellet.data" --steps 20 --repeats 1 \
  --scenarios "$src/scenarios/paper" --json "$work/bench_d.json" >/dev/null || fail "bench workload d"
python3 -c "
import json, sys
e = json.load(open('$work/bench_d.json'))[0]
assert e['workload'] == 'd' and e['bonds'] == $bonds and e['particles'] == $atoms, e
" || fail "bench workload d did not run the file's pellet with its bonds"

# (t) Bench workload e: a bed of pellet copies bonds inside each copy only.
for n in 1 3; do
  "$pelletdem" bench --workloads e --pellets $n --steps 10 --repeats 1 \
    --scenarios "$src/scenarios/paper" --json "$work/bed_$n.json" >/dev/null || fail "bench e, $n pellets"
done
python3 -c "
import json
one, three = (json.load(open('$work/bed_%d.json' % n))[0] for n in (1, 3))
assert three['particles'] == 3 * one['particles'] == 3 * 961, (one['particles'], three['particles'])
assert three['bonds'] == 3 * one['bonds'] > 3000, (one['bonds'], three['bonds'])
" || fail "bench e: the copies' spheres or bonds are not three times one pellet's"

echo "cli_end_to_end: all checks passed"
