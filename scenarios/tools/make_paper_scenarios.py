#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Writes the paper's scenarios from its tables (data/paper_tables.json, a copy of the
paper tables kept with the project):

  scenarios/packings/tmw_<N>.json                      packing specs (pelletdem pack)
  scenarios/paper/tmw_<N>_<test>_crm1.2.json           Table 5 runs (CRM 1.2)
  scenarios/paper/tmw_<N>_<test>_cn<CN>.json           constant coordination number runs

Table 2 inputs: particles E 15 GPa, nu 0.25, mu_s 0.5, mu_r 0.5, e 0.5; plates E 7.6 GPa
(nu 0.3, docs/theory.md §10 (A6)), particle-plate mu_s 1, mu_r 0, e 1e-4; bonds E 0.55 GPa, nu 0.3,
radius multiplier 1, S_C/S_T/S_S 70/35/15 MPa, CoV 0.8. Pellet 6 x 20 mm, 0.737 g.
Plates close at 10 mm/s (relative, docs/theory.md §10 (A16)). Bond damping is not reported in the paper;
stiffness-proportional with xi = 0.1 at omega_max is used (docs/theory.md §10 (A10))."""
import json
from pathlib import Path

here = Path(__file__).resolve().parent
root = here.parent
tables = json.loads((root.parent / "data" / "paper_tables.json").read_text())
inputs = tables["table2_model_inputs"]

def packing_params(row):
    return {"count": row["n_spheres"], "diameter": 6e-3, "length": 20e-3,
            "min_radius": row["r_min_mm"] * 1e-3, "max_radius": row["r_max_mm"] * 1e-3,
            "porosity": row["porosity_pct"] / 100.0, "algorithm": "growth_relaxation"}

def scenario(row, test, crm=None, cn=None):
    n = row["n_spheres"]
    tag = f"crm{crm}" if crm is not None else f"cn{cn}"
    bond = {"model": "timoshenko_beam",
            "params": {"youngs_modulus": inputs["bond"]["E_GPa"] * 1e9, "poisson_ratio": inputs["bond"]["nu"],
                       "radius_multiplier": inputs["bond"]["radius_multiplier"],
                       "compressive_strength": inputs["bond"]["S_C_MPa"] * 1e6,
                       "tensile_strength": inputs["bond"]["S_T_MPa"] * 1e6,
                       "shear_strength": inputs["bond"]["S_S_MPa"] * 1e6,
                       "compressive_cov": inputs["bond"]["cov_C"], "tensile_cov": inputs["bond"]["cov_T"],
                       "shear_cov": inputs["bond"]["cov_S"],
                       "damping": {"type": "stiffness_proportional", "ratio": 0.1}}}
    if crm is not None:
        bond["contact_radius_multiplier"] = crm
    else:
        bond["target_coordination_number"] = cn
    p = inputs["particle"]
    pg = inputs["particle_geometry"]
    return f"tmw_{n}_{test}_{tag}", {
        "name": f"tmw_{n}_{test}_{tag}",
        "description": f"TMW pellet, Table 3 packing of {n} spheres, {test} compression at 10 mm/s, "
                       + (f"CRM {crm}" if crm is not None else f"coordination number {cn}") + ".",
        "seed": 1,
        "materials": {
            "tmw": {"youngs_modulus": p["E_GPa"] * 1e9, "poisson_ratio": p["nu"], "density": 1304.0},
            "steel": {"youngs_modulus": inputs["geometry"]["E_GPa"] * 1e9, "poisson_ratio": 0.3,
                      "density": inputs["geometry"]["density_kg_m3"]}},
        "interactions": [
            {"materials": ["tmw", "tmw"], "friction": p["mu_static_pp"], "rolling_friction": p["mu_rolling_pp"],
             "restitution": p["restitution_pp"]},
            {"materials": ["tmw", "steel"], "friction": pg["mu_static"], "rolling_friction": pg["mu_rolling"],
             "restitution": pg["restitution"]}],
        "particles": {"material": "tmw", "target_mass": inputs["test"]["pellet_mass_g"] * 1e-3,
                      "generator": {"model": "cylinder_packing", "params": packing_params(row)}},
        "contact": {"model": "hertz_mindlin", "params": {"rolling_model": "cdt"}},
        "bond": bond,
        "protocol": {"type": test, "plate_material": "steel", "closing_speed": 0.010,
                     "plate_speed_mode": "relative", "max_strain": 0.3},
        "time_step": {
            "mode": "auto",
            "rayleigh_fraction": 0.25,
            "bond_fraction": 0.8,
            "contact_fraction": 0.5,
        },
        "domain": {"on_exit": "remove"},
        "stop": {"max_wall_time": 14400},
        "output": {"vtk_frames": 40, "force_samples": 2000}}

(root / "packings").mkdir(exist_ok=True)
(root / "paper").mkdir(exist_ok=True)
for row in tables["table3_packings"]:
    n = row["n_spheres"]
    spec = {"name": f"tmw_{n}", "description": f"Table 3 packing, {n} spheres (TMW pellet 6 x 20 mm, 0.737 g)",
            "seed": 1, "generator": {"model": "cylinder_packing", "params": packing_params(row)},
            "target_mass": 0.737e-3}
    (root / "packings" / f"tmw_{n}.json").write_text(json.dumps(spec, indent=2) + "\n")
    for test in ("uniaxial", "diametrical"):
        variants = [scenario(row, test, crm=1.2)] + [scenario(row, test, cn=cn) for cn in tables["coordination_numbers_studied"]]
        for name, doc in variants:
            (root / "paper" / f"{name}.json").write_text(json.dumps(doc, indent=2) + "\n")
print("wrote scenarios/packings and scenarios/paper")
