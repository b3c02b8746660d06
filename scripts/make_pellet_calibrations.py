#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Writes scenarios/calibration/<pellet>_961.json for the six Table 4 pellets other than TMW.

Each starts from the calibrated TMW point (docs/calibration/tmw_961.json: its `parameters`, the
absolute bond values and options, become the file's `overrides`) with the same three free
factors as tmw_961: bond Young's modulus, the three strengths together, their three CoVs
together. The start factors scale the TMW point by the pellet's mean (uniaxial and diametrical)
experimental E and sigma_f over TMW's; each pellet keeps its own density through the pellet mass.

A pellet whose Table 4 strengths allow a diametrical-to-uniaxial ratio of at most 1.6 inside
±1σ (RS, TA250, RA, TA265; docs/calibration/strength_ratio.md: the 961 packing gives 1.56–1.97
with the three factors) gets a fourth factor, the tensile strength alone (0.3–1.5, log, start 1:
the start point stays the one already run, so its kept runs are reused). It is the one lever
found that lowers the ratio (docs/calibration.md).

TA250 and RA, whose start points had not been run to an end when the tensile-split probes
(scenarios/studies/{rs,ta250}_961_tensile_split_*.json) were, start where those probes put the
lowest ratio: the tensile strength x0.4 and the three strengths x2.26 on the scaled start (so the
tensile strength itself stays about the same and the compressive and shear ones rise). RS and
TA265 keep the start already run (RS: four evaluations kept; TA265: its bound, 1.03, is out of
reach of any factor).
"""
import json
import pathlib

root = pathlib.Path(__file__).resolve().parent.parent
tmw = json.loads((root / "docs" / "calibration" / "tmw_961.json").read_text())
tables = json.loads((root / "data" / "paper_tables.json").read_text())
experiments = {e["code"]: e for e in tables["table4_experiments"]}
# The pellet mass of a 6 x 20 mm cylinder at the pellet's density (TMW: 0.737 g at 1304 kg/m3).
tmw_mass, tmw_density = 0.000737, experiments["TMW"]["density_kg_m3"][0]


# Pellets whose ±1σ strength bands allow at most this diametrical-to-uniaxial ratio get the
# tensile factor.
RATIO_BOUND_FOR_TENSILE_FACTOR = 1.6
# Pellets started at the tensile-split probe's lowest-ratio point: (strength factor over the
# scaled start, tensile factor). The TA250 probe gave 1.56 there against 1.68 at tensile x1.
TENSILE_SPLIT_START = {"TA250": (2.6 / 1.1499, 0.4), "RA": (2.6 / 1.1499, 0.4)}


def ratio_bound(e):
    """The largest diametrical-to-uniaxial strength ratio with both strengths inside ±1σ."""
    (mu, su), (md, sd) = e["uniaxial"]["stress_MPa"], e["diametrical"]["stress_MPa"]
    return (md + sd) / (mu - su)


def mean_of_tests(e, key):
    return 0.5 * (e["uniaxial"][key][0] + e["diametrical"][key][0])


overrides = {k: v for k, v in tmw["parameters"].items() if not k.startswith("/particles/")}
for code, e in experiments.items():
    if code == "TMW":
        continue
    name = f"{code.lower()}_961"
    e_factor = mean_of_tests(e, "E_MPa") / mean_of_tests(experiments["TMW"], "E_MPa")
    s_factor = mean_of_tests(e, "stress_MPa") / mean_of_tests(experiments["TMW"], "stress_MPa")
    split_strength, split_tensile = TENSILE_SPLIT_START.get(code, (1.0, 1.0))
    doc = {
        "name": name,
        "description": (
            f"{code} pellet (Table 4) on the 961-sphere Table 3 packing at CRM 1.2, at the converged "
            "time step: the same free factors as tmw_961.json (bond E, the three strengths, their "
            "CoVs) around the calibrated TMW point (its parameters are the overrides), started from "
            f"E x{e_factor:.3f} and strengths x{s_factor:.3f} (the pellet's mean experimental E and "
            f"sigma_f over TMW's), its density {e['density_kg_m3'][0]} kg/m3 through the pellet mass. "
            + ("Its Table 4 strengths allow a diametrical-to-uniaxial ratio of at most "
               f"{ratio_bound(e):.2f}, below the packing's 1.56-1.97, so the tensile strength alone "
               "is a fourth factor ("
               + (f"started at x{split_tensile:g} with the three strengths x{split_strength:.3f} "
                  "higher, the tensile-split probe's lowest-ratio point"
                  if code in TENSILE_SPLIT_START else "start 1") + "). "
               if ratio_bound(e) <= RATIO_BOUND_FOR_TENSILE_FACTOR else "")
            + "Written by scripts/make_pellet_calibrations.py."),
        "tests": {"uniaxial": "../paper/tmw_961_uniaxial_crm1.2.json",
                  "diametrical": "../paper/tmw_961_diametrical_crm1.2.json"},
        "overrides": {**overrides, "/particles/target_mass":
                      round(tmw_mass * e["density_kg_m3"][0] / tmw_density, 9)},
        "targets": {"file": "../../data/paper_tables.json", "pellet": code},
        "kpis": ["peak_stress", "strain_at_peak", "youngs_modulus"],
        # E and the strengths on a log scale from a third to three times the start, so the
        # start sits mid-range (BOBYQA's first step must fit between it and the bounds).
        "parameters": [
            {"name": "bond_E_factor", "multiply": ["/bond/params/youngs_modulus"],
             "min": round(e_factor / 3, 4), "max": round(e_factor * 3, 4),
             "start": round(e_factor, 4), "scale": "log"},
            {"name": "strength_factor",
             "multiply": ["/bond/params/tensile_strength", "/bond/params/compressive_strength",
                          "/bond/params/shear_strength"],
             "min": round(s_factor / 3, 4), "max": round(s_factor * 3, 4),
             "start": round(s_factor * split_strength, 4), "scale": "log"},
            {"name": "cov_factor",
             "multiply": ["/bond/params/tensile_cov", "/bond/params/compressive_cov",
                          "/bond/params/shear_cov"],
             "min": 0.5, "max": 1.0 / max(tmw["parameters"].get("/bond/params/tensile_cov", 0.8),
                                          1e-9), "start": 1.0},
        ] + ([{"name": "tensile_factor", "multiply": ["/bond/params/tensile_strength"],
                "min": 0.3, "max": 1.5, "start": split_tensile, "scale": "log"}]
             if ratio_bound(e) <= RATIO_BOUND_FOR_TENSILE_FACTOR else []),
        "realisations": {"seeds": [1, 2, 3]},
        "screening": {"points": 0},
        "optimizer": {"algorithm": "bobyqa", "max_evaluations": 12, "initial_step": 0.15,
                      "xtol": 0.02, "stop_objective": 0.1, "stop_max_abs_z": 1.0},
    }
    path = root / "scenarios" / "calibration" / f"{name}.json"
    path.write_text(json.dumps(doc, indent=2) + "\n")
    print(f"wrote {path.relative_to(root)}")
