#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Runs the paper reproduction study and writes docs/reproduction.md with its plots.

  scripts/reproduction_study.py [--pelletdem build/bin/pelletdem] [--threads N]
                                [--packings 961 2202 ...] [--variants crm1.2 cn3.49 ...]
                                [--tests uniaxial diametrical] [--reuse] [--report-only]

Each run is `pelletdem run scenarios/paper/tmw_<N>_<test>_<variant>.json --out out/study/<name>`;
--reuse skips runs whose summary.json already exists. The report compares our KPIs with
Table 5 (CRM 1.2) and Table 4 (TMW experiments), lists broken-bond mode fractions (Fig. 13)
and plots peak stress against coordination number and porosity (Figs. 10-12)."""
import argparse
import json
import math
import subprocess
import sys
import time
from pathlib import Path

root = Path(__file__).resolve().parent.parent
tables = json.loads((root / "data" / "paper_tables.json").read_text())
table5 = {r["n_spheres"]: r for r in tables["table5_simulations_crm_1_2"]}
table3 = {r["n_spheres"]: r for r in tables["table3_packings"]}
tmw = tables["table4_experiments"][0]

ap = argparse.ArgumentParser()
ap.add_argument("--pelletdem", default=str(root / "build" / "bin" / "pelletdem"))
ap.add_argument("--threads", type=int, default=2)
ap.add_argument("--packings", type=int, nargs="*", default=[961, 2202, 3134, 5683, 7965])
ap.add_argument("--variants", nargs="*", default=["crm1.2", "cn3.49", "cn4.19", "cn4.72"])
ap.add_argument("--tests", nargs="*", default=["uniaxial", "diametrical"])
ap.add_argument("--reuse", action="store_true")
ap.add_argument("--report-only", action="store_true", help="write the report from the runs already done")
ap.add_argument("--sensitivity", action="store_true",
                help="also run the 961 uniaxial sensitivity variants (bond damping, docs/theory.md §10 (A3))")
args = ap.parse_args()

# Sensitivity variants of the 961 uniaxial CRM 1.2 run: name suffix -> (description, edit of the scenario).
def set_damping(ratio):
    def edit(doc):
        doc["bond"]["params"]["damping"]["ratio"] = ratio
    return edit

def set_contact_while_bonded(doc):
    doc["bond"]["contact_while_bonded"] = True

def scale_strengths(factor):
    def edit(doc):
        for key in ("compressive_strength", "tensile_strength", "shear_strength"):
            doc["bond"]["params"][key] *= factor
    return edit

sensitivity = {
    "xi0.05": ("bond damping ξ_b = 0.05 (docs/theory.md §10 (A10), production check)", set_damping(0.05)),
    "xi0.2": ("bond damping ξ_b = 0.2 (docs/theory.md §10 (A10), production check)", set_damping(0.2)),
    "hm_bonded": ("Hertz–Mindlin also between overlapping bonded spheres (docs/theory.md §10 (A3) alternative, EDEM-like)",
                  set_contact_while_bonded),
    "strength_x2": ("all three mean bond strengths doubled (does the peak scale with strength?)",
                    scale_strengths(2.0)),
}

out_root = root / "out" / "study"
results = {}
for n in args.packings:
    for test in args.tests:
        for variant in args.variants:
            name = f"tmw_{n}_{test}_{variant}"
            out = out_root / name
            summary = out / "summary.json"
            if not args.report_only and not (args.reuse and summary.exists()):
                t0 = time.time()
                print(f"running {name} ...", flush=True)
                rc = subprocess.call([args.pelletdem, "run", str(root / "scenarios" / "paper" / f"{name}.json"),
                                      "--out", str(out), "--threads", str(args.threads), "--quiet", "--overwrite"])
                print(f"  finished with exit code {rc} after {time.time() - t0:.0f} s", flush=True)
            if summary.exists():
                results[name] = json.loads(summary.read_text())

sensitivity_results = {}
base_name = "tmw_961_uniaxial_crm1.2"
for suffix, (_, edit) in sensitivity.items():
    name = f"{base_name}_{suffix}"
    out = out_root / name
    summary = out / "summary.json"
    if args.sensitivity and not args.report_only and not (args.reuse and summary.exists()):
        doc = json.loads((root / "scenarios" / "paper" / f"{base_name}.json").read_text())
        doc["name"] = name
        edit(doc)
        out.mkdir(parents=True, exist_ok=True)
        scenario = out_root / f"{name}.json"
        scenario.write_text(json.dumps(doc, indent=2))
        t0 = time.time()
        print(f"running {name} ...", flush=True)
        rc = subprocess.call([args.pelletdem, "run", str(scenario), "--out", str(out),
                              "--threads", str(args.threads), "--quiet", "--overwrite"])
        print(f"  finished with exit code {rc} after {time.time() - t0:.0f} s", flush=True)
    if summary.exists():
        sensitivity_results[suffix] = json.loads(summary.read_text())

def kpi(s, key, scale=1.0):
    v = s.get(key)
    return None if v is None else v * scale

def fmt(v, digits=2):
    return "–" if v is None else f"{v:.{digits}f}"

lines = ["# Reproduction of the paper's simulations", "",
         "Generated by `scripts/reproduction_study.py` (`make study`). Our runs: TMW inputs of Table 2, the",
         "Table 3 packings generated by `cylinder_packing` (growth-relaxation), Timoshenko beam bonds with",
         "stiffness-proportional damping ξ_b = 0.1 (the paper reports none, docs/theory.md §10 (A10)), plates closing at 10 mm/s",
         "(relative, docs/theory.md §10 (A16)), Δt = min(0.25 Δt_Rayleigh, 0.8 Δt_bond). KPIs by docs/theory.md §7.4–7.5.", "",
         "## Table 5 (CRM 1.2): ours beside the paper", "",
         "| N | test | σ_f ours (MPa) | σ_f paper | ours/paper | ε_f ours | ε_f paper | E ours (MPa) | E paper | ours/paper | CN | status | wall time (s) |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
for n in args.packings:
    for test in args.tests:
        s = results.get(f"tmw_{n}_{test}_crm1.2")
        p = table5[n][test]
        if s is None:
            lines.append(f"| {n} | {test} | not run | {p['stress_MPa']} | – | – | {p['strain']} | – | {p['E_MPa']} | – | – | – | – |")
            continue
        sigma, e_mod = kpi(s, 'peak_stress_Pa', 1e-6), kpi(s, 'youngs_modulus_Pa', 1e-6)
        lines.append(f"| {n} | {test} | {fmt(sigma)} | {p['stress_MPa']} | {fmt(sigma / p['stress_MPa'])} | "
                     f"{fmt(kpi(s, 'strain_at_peak'), 3)} | {p['strain']} | {fmt(e_mod, 0)} | "
                     f"{p['E_MPa']} | {fmt(e_mod / p['E_MPa'])} | {fmt(s.get('coordination_number'), 2)} | {s['status']} | "
                     f"{fmt(s['wall_time_s'], 0)} |")
lines += ["", "Rows marked \"not run\" have not been computed (`make study` runs them).", "",
          "## Constant coordination number (Figs. 10–11)", "",
          "| N | test | target CN | CN | σ_f (MPa) | ε_f | E (MPa) | status | wall time (s) |",
          "|---|---|---|---|---|---|---|---|---|"]
for n in args.packings:
    for test in args.tests:
        for variant in args.variants:
            s_ = results.get(f"tmw_{n}_{test}_{variant}")
            if s_ is None or not variant.startswith("cn"):
                continue
            lines.append(f"| {n} | {test} | {variant[2:]} | {fmt(s_.get('coordination_number'), 2)} | "
                         f"{fmt(kpi(s_, 'peak_stress_Pa', 1e-6))} | {fmt(kpi(s_, 'strain_at_peak'), 3)} | "
                         f"{fmt(kpi(s_, 'youngs_modulus_Pa', 1e-6), 0)} | {s_['status']} | {fmt(s_['wall_time_s'], 0)} |")
lines += ["", "## Sensitivity of the 961 uniaxial run (CRM 1.2)", "",
          "| variant | σ_f (MPa) | change vs base | ε_f | E (MPa) | broken T/C/S | status | wall time (s) |",
          "|---|---|---|---|---|---|---|---|"]
base = results.get(base_name)
for suffix, (label, _) in sensitivity.items():
    s_ = sensitivity_results.get(suffix)
    if s_ is None or base is None:
        lines.append(f"| {label} | not run | – | – | – | – | – | – |")
        continue
    m = s_["bonds_broken_by_mode"]
    change = s_["peak_stress_Pa"] / base["peak_stress_Pa"] - 1.0
    lines.append(f"| {label} | {fmt(kpi(s_, 'peak_stress_Pa', 1e-6))} | {change * 100:+.1f} % | "
                 f"{fmt(kpi(s_, 'strain_at_peak'), 3)} | {fmt(kpi(s_, 'youngs_modulus_Pa', 1e-6), 0)} | "
                 f"{m['tension']}/{m['compression']}/{m['shear']} | {s_['status']} | {fmt(s_['wall_time_s'], 0)} |")
# Trends of docs/theory.md §9, computed from the runs.
lines += ["", "## Trends (docs/theory.md §9), from these runs", ""]
for test in args.tests:
    done = [(n, results[f"tmw_{n}_{test}_crm1.2"]) for n in args.packings if f"tmw_{n}_{test}_crm1.2" in results]
    if len(done) < 2:
        continue
    ours = [n for n, _ in sorted(done, key=lambda x: -x[1]["peak_stress_Pa"])]
    paper = [n for n in sorted([n for n, _ in done], key=lambda n: -table5[n][test]["stress_MPa"])]
    ratios = {key: [kpi(s_, k, scale) / table5[n][test][pk] for n, s_ in done]
              for key, k, scale, pk in (("σ_f", "peak_stress_Pa", 1e-6, "stress_MPa"),
                                        ("ε_f", "strain_at_peak", 1.0, "strain"),
                                        ("E", "youngs_modulus_Pa", 1e-6, "E_MPa"))}
    lines.append(f"- {test}, CRM 1.2: packings from strongest to weakest, ours {ours}, paper {paper}"
                 f" ({'same order' if ours == paper else 'different order'}). Ours/paper: "
                 + "; ".join(f"{k} {min(v):.2f}–{max(v):.2f}" for k, v in ratios.items()) + ".")
for n in args.packings:
    for test in args.tests:
        pts = [(results[f"tmw_{n}_{test}_{v}"]["coordination_number"], results[f"tmw_{n}_{test}_{v}"]["peak_stress_Pa"] * 1e-6)
               for v in args.variants if f"tmw_{n}_{test}_{v}" in results]
        if len(pts) < 3:
            continue
        mx = sum(x for x, _ in pts) / len(pts)
        my = sum(y for _, y in pts) / len(pts)
        sxx = sum((x - mx) ** 2 for x, _ in pts)
        syy = sum((y - my) ** 2 for _, y in pts)
        sxy = sum((x - mx) * (y - my) for x, y in pts)
        r = sxy / (sxx * syy) ** 0.5 if sxx > 0 and syy > 0 else float("nan")
        lines.append(f"- {n} {test}: peak stress against CN over {len(pts)} runs: slope {sxy / sxx:.2f} MPa per bond/particle, "
                     f"correlation r = {r:.3f} (trend 1: linear rise, high correlation).")
shares = [s_["bonds_broken_by_mode"]["tension"] / max(1, sum(s_["bonds_broken_by_mode"].values()))
          for s_ in results.values()]
if shares:
    lines.append(f"- Tension's share of the broken-bond modes: {min(shares):.2f}–{max(shares):.2f} over all runs "
                 "(trend 4: tension dominant, compression and shear minor).")

notes = root / "docs" / "reproduction_discussion.md"
lines += ["", "## Where we differ, and why we may", ""]
lines += notes.read_text().splitlines() if notes.exists() else ["(docs/reproduction_discussion.md is missing)"]
lines += ["", "## Broken-bond modes (Fig. 13): fractions of the initial bonds, at the peak and at the end", "",
          "A bond can break in several modes in the same step, so the modes need not sum to the total.", "",
          "| run | bonds | broken at peak | T / C / S at peak | broken at end | T / C / S at end | tension share at end |",
          "|---|---|---|---|---|---|---|"]
for name, s_ in sorted(results.items()):
    b = s_["bonds_broken_by_mode"]
    p_ = s_.get("bonds_broken_at_peak", {})
    n0 = max(1, s_["bonds_initial"])
    modes_end = b["tension"] + b["compression"] + b["shear"]
    lines.append(f"| {name} | {s_['bonds_initial']} | {p_.get('total', 0) / n0:.3f} | "
                 f"{p_.get('tension', 0) / n0:.3f} / {p_.get('compression', 0) / n0:.3f} / {p_.get('shear', 0) / n0:.3f} | "
                 f"{s_['bonds_broken'] / n0:.3f} | {b['tension'] / n0:.3f} / {b['compression'] / n0:.3f} / "
                 f"{b['shear'] / n0:.3f} | {b['tension'] / max(1, modes_end):.2f} |")
lines += ["", "## TMW experiments (Table 4) beside our CRM 1.2 runs", "",
          "Experiment: mean ± standard deviation. Ours: each packing at CRM 1.2.", "",
          "| test | σ_f exp. (MPa) | σ_f ours (MPa) | ε_f exp. | ε_f ours | E exp. (MPa) | E ours (MPa) |",
          "|---|---|---|---|---|---|---|"]
for test in args.tests:
    e = tmw[test]
    ours = [results.get(f"tmw_{n}_{test}_crm1.2") for n in args.packings]
    ours = [(n, s_) for n, s_ in zip(args.packings, ours) if s_ is not None]
    lines.append(f"| {test} | {e['stress_MPa'][0]} ± {e['stress_MPa'][1]} | "
                 + ", ".join(f"{fmt(kpi(s_, 'peak_stress_Pa', 1e-6), 1)} ({n})" for n, s_ in ours)
                 + f" | {e['strain'][0]} ± {e['strain'][1]} | "
                 + ", ".join(f"{fmt(kpi(s_, 'strain_at_peak'), 3)}" for n, s_ in ours)
                 + f" | {e['E_MPa'][0]} ± {e['E_MPa'][1]} | "
                 + ", ".join(f"{fmt(kpi(s_, 'youngs_modulus_Pa', 1e-6), 0)}" for n, s_ in ours) + " |")
lines.append("")

# Cross-run figures (Figs. 10-13): stress at failure against CN (every variant) and porosity
# (CRM 1.2), each test's linear fit and R² in the legend; the break modes at the peak per packing.
sys.dont_write_bytecode = True  # no __pycache__ in scripts/
sys.path.insert(0, str(root / "scripts"))
import cross_run_figures as xr  # noqa: E402

docs = root / "docs"
docs.mkdir(exist_ok=True)
plots = []
by_cn, by_porosity, modes = {}, {}, {}
for name, s in sorted(results.items()):
    _, n, test, variant = name.split("_", 3)
    by_cn.setdefault(test, []).append((s.get("coordination_number", math.nan), s.get("peak_stress_Pa", math.nan)))
    if variant == "crm1.2":
        by_porosity.setdefault(test, []).append((table3[int(n)]["porosity_pct"], s.get("peak_stress_Pa", math.nan)))
        p_ = s.get("bonds_broken_at_peak", {})
        total = p_.get("total", 0)
        if total:
            modes[f"{n} {test}"] = tuple(p_.get(m, 0) / total for m in ("tension", "compression", "shear"))
for groups, x_key, stem in ((by_cn, "coordination_number", "reproduction_peak_vs_cn"),
                            (by_porosity, "porosity_pct", "reproduction_peak_vs_porosity")):
    written, fits = xr.scatter(groups, x_key, "peak_stress_Pa", docs / stem)
    if written:
        plots.append(f"{stem}.png")
    for test, a, b, r2 in fits:
        lines.append(f"- {stem[len('reproduction_'):]}: {test}: σ_f = {a:.2f} + {b:.2f}·x MPa, R² = {r2:.3f}.")
if modes and xr.mode_bars(modes, docs / "reproduction_break_modes", "bonds broken at the peak, CRM 1.2"):
    plots.append("reproduction_break_modes.png")
lines += [f"![{p}]({p})" for p in plots]
lines += ["", "## Stress-strain curves of the runs", ""]
for name in sorted(results):
    png = out_root / name / "stress_strain.png"
    if png.exists():
        target = docs / f"reproduction_{name}.png"
        target.write_bytes(png.read_bytes())
        lines.append(f"![{name}]({target.name})")
(docs / "reproduction.md").write_text("\n".join(lines) + "\n")
print(f"wrote {docs / 'reproduction.md'} ({len(results)} runs)")
