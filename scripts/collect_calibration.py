#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Collects finished calibrations into docs/.

For every scenarios/calibration/<name>.json whose run in out/calibration/<name>/ has a
calibration.json, copies it to docs/calibration/<name>.json with the history (CSV), the
sensitivity table and the calibrated stress-strain plots, and rewrites
docs/calibration_results.md: parameters and KPIs against experiment, one row per test.
"""
import argparse
import csv
import json
import pathlib
import shutil

root = pathlib.Path(__file__).resolve().parent.parent
parser = argparse.ArgumentParser(description=__doc__)
parser.add_argument("--out", default=str(root / "out" / "calibration"), help="calibration outputs")
args = parser.parse_args()
out_root = pathlib.Path(args.out)
docs = root / "docs" / "calibration"
docs.mkdir(parents=True, exist_ok=True)

KPIS = [("peak_stress", "σ_f (MPa)", 1e-6, 2), ("strain_at_peak", "ε_f", 1.0, 3),
        ("youngs_modulus", "E (MPa)", 1e-6, 0)]


def pm(mean, sd, scale, digits):
    return f"{mean * scale:.{digits}f} ± {sd * scale:.{digits}f}"


def kpi_cell(mean, sd, target_mean, target_sd, z, scale, digits):
    """A KPI against its experiment: "mean ± sd vs mean ± sd (z ...)"."""
    return (f"{pm(mean, sd, scale, digits)} vs {pm(target_mean, target_sd, scale, digits)}"
            f" (z {z:+.2f})")


def history_file(name):
    """A calibration's evaluations: this machine's run, else the copy collected with a finished
    calibration, else the one kept with the runs of an unfinished one; the first that holds an
    evaluation (None: none does)."""
    for h in (out_root / name / "history.csv", docs / f"{name}_history.csv",
              docs / "progress" / name / "history.csv"):
        if h.exists() and list(csv.DictReader(open(h))):
            return h
    return None


TABLE4_KEYS = {"peak_stress": ("stress_MPa", 1e6), "strain_at_peak": ("strain", 1.0),
               "youngs_modulus": ("E_MPa", 1e6)}


def in_progress_rows(name, spec, path):
    """Rows for the best evaluation so far (lowest objective) of an unfinished calibration."""
    history = [r for r in csv.DictReader(open(path)) if r["objective"] not in ("", "nan")]
    if not history:
        return [f"| {name} | not run yet | | | | | | |"]
    best = min(history, key=lambda r: float(r["objective"]))
    targets_file = (root / "scenarios" / "calibration" / spec["targets"]["file"]).resolve()
    table4 = {e["code"]: e for e in json.loads(targets_file.read_text())["table4_experiments"]}
    experiment = table4[spec["targets"]["pellet"]]
    # A factor added to the file after an evaluation was run is missing from its history.
    params = ", ".join(f"{p['name']} {float(best[p['name']]):.3g}" for p in spec["parameters"]
                       if best.get(p["name"]) not in (None, ""))
    runs = sum(int(r["runs"]) for r in history)
    out = []
    for test in sorted(t for t in ("diametrical", "uniaxial") if t in spec["tests"]):
        cells = []
        for key, _, scale, digits in KPIS:
            column = f"{test}_{key}_mean" + ("_Pa" if key != "strain_at_peak" else "")
            sd_column = column.replace("_mean", "_sd")
            if column not in best or best[column] == "":
                cells.append("–")
                continue
            t_key, t_scale = TABLE4_KEYS[key]
            t_mean, t_sd = (v * t_scale for v in experiment[test][t_key])
            z = float(best[f"{test}_{key}_z"])
            cells.append(kpi_cell(float(best[column]), float(best[sd_column]), t_mean, t_sd, z,
                                  scale, digits))
        out.append(f"| {name} | {test} | {params} | " + " | ".join(cells) +
                   f" | in progress: best of {len(history)} evaluations so far (max abs z "
                   f"{float(best['max_abs_z']):.2f}) | {len(history)} / {runs} / – |")
    return out


rows = []
for spec_file in sorted((root / "scenarios" / "calibration").glob("*.json")):
    name = spec_file.stem
    run = out_root / name
    cal_file = run / "calibration.json"
    if cal_file.exists():
        shutil.copy(cal_file, docs / f"{name}.json")
        for extra, target in [("history.csv", f"{name}_history.csv"),
                              ("sensitivity.md", f"{name}_sensitivity.md")]:
            if (run / extra).exists():
                shutil.copy(run / extra, docs / target)
        for png in run.glob("calibrated_*.png"):
            shutil.copy(png, docs / f"{name}_{png.stem.removeprefix('calibrated_')}.png")
    elif (docs / f"{name}.json").exists():
        cal_file = docs / f"{name}.json"  # collected earlier (its outputs are on another machine)
    else:
        history = history_file(name)
        if history is None:
            rows.append(f"| {name} | not run yet | | | | | | |")
        else:
            rows += in_progress_rows(name, json.loads(spec_file.read_text()), history)
        continue
    cal = json.loads(cal_file.read_text())
    params = ", ".join(f"{k} {v:.3g}" for k, v in cal["parameter_values"].items())
    for test in sorted(cal["targets"]):
        cells = []
        for key, _, scale, digits in KPIS:
            k = cal["kpis"].get(test, {}).get(key)
            t = cal["targets"][test].get(key)
            if k is None or t is None:
                cells.append("–")
                continue
            cells.append(kpi_cell(k["mean"], k["sd"], t["mean"], t["sd"], cal["z_scores"][test][key],
                                  scale, digits))
        rows.append(f"| {name} | {test} | {params} | " + " | ".join(cells) +
                    f" | {'yes' if cal['every_kpi_within_1_sigma'] else 'no'} (max abs z {cal['max_abs_z']:.2f})"
                    f" | {cal['evaluations']} / {cal['runs']} / {cal.get('runs_wall_time_s', cal['wall_time_s']) / 60:.0f} min |")

def trade_off(name, path):
    """Per evaluation the misfit of each test (mean z^2 over its KPIs), Pareto front marked."""
    rows = list(csv.DictReader(open(path)))
    tests = sorted({k.split("_")[0] for k in rows[0] if k.endswith("_z") and k != "max_abs_z"})
    if len(tests) < 2:
        return ""
    points = []
    for r in rows:
        misfit = []
        for t in tests:
            zs = [float(v) for k, v in r.items() if k.startswith(t + "_") and k.endswith("_z") and v]
            misfit.append(sum(z * z for z in zs) / len(zs) if zs else float("inf"))
        points.append((int(r["evaluation"]), misfit, r))
    front = {e for e, m, _ in points
             if not any(all(o[i] <= m[i] for i in range(len(m))) and o != m for _, o, _ in points)}
    params = [k for k in rows[0] if k not in ("evaluation", "phase", "objective", "max_abs_z", "runs",
                                              "runs_without_kpis") and not k.startswith(tuple(tests))]
    out = [f"\n### {name}: the two tests' misfits per evaluation\n",
           "Misfit = mean z² over the test's KPIs; * marks the Pareto front (no other evaluation fits "
           "both tests better).\n",
           "| evaluation | " + " | ".join(params) + " | " + " | ".join(f"{t} misfit" for t in tests)
           + " | max abs z | front |", "|" + "---|" * (len(params) + len(tests) + 3)]
    for e, m, r in points:
        out.append(f"| {e} | " + " | ".join(f"{float(r[p]):.3g}" for p in params) + " | "
                   + " | ".join(f"{v:.2f}" for v in m) + f" | {float(r['max_abs_z']):.2f} | "
                   + ("*" if e in front else "") + " |")
    return "\n".join(out) + "\n"


trade_offs = ""
for spec_file in sorted((root / "scenarios" / "calibration").glob("*.json")):
    h = history_file(spec_file.stem)
    if h is not None:
        trade_offs += trade_off(spec_file.stem, h)

header = ("| calibration | test | parameters (factors on the calibration file's base values: its overrides, else the base scenario) | "
          + " | ".join(f"{label}: simulated vs experiment" for _, label, _, _ in KPIS)
          + " | every KPI within ±1σ | evaluations / runs / run time (sum of the runs' wall times) |\n|" + "---|" * 8)
text = ("# Calibration results\n\n"
        "Generated by `scripts/collect_calibration.py` from `out/calibration/` (`make calibrate-all`), "
        "and from the earlier results in `docs/calibration/` for the calibrations not run here; "
        "the method is in [calibration.md](calibration.md). Simulated values are the mean ± sample "
        "standard deviation over the strength realisations of the best point; experiment is Table 4's "
        "mean ± standard deviation; z = (simulated mean − experimental mean)/σ_exp.\n\n"
        + header + "\n" + "\n".join(rows) + "\n" + trade_offs)
(root / "docs" / "calibration_results.md").write_text(text)
print(text)
