#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Writes scenarios/bonded_pull.json: a jittered 4x4x10 block of spheres bonded by the
Timoshenko beam (Table 2 bond inputs, CRM 1.2), gripped by its two end layers, which are
moved apart at 50 mm/s each until the block fails. Deterministic (fixed seed)."""
import json
import random
from pathlib import Path

rng = random.Random(3)
r, spacing, jitter, layers = 0.2e-3, 0.41e-3, 0.004e-3, 10
speed = 0.05
spheres = []
for z in range(layers):
    for y in range(4):
        for x in range(4):
            pos = [spacing * x + rng.uniform(-jitter, jitter),
                   spacing * y + rng.uniform(-jitter, jitter),
                   spacing * z + rng.uniform(-jitter, jitter)]
            s = {"position": pos, "radius": r * (1 + 0.03 * rng.uniform(-1, 1))}
            if z == 0:
                s.update({"kinematic": True, "velocity": [0, 0, -speed]})
            elif z == layers - 1:
                s.update({"kinematic": True, "velocity": [0, 0, speed]})
            spheres.append(s)

scenario = {
    "name": "bonded_pull",
    "description": "A bonded 4x4x10 block pulled apart by its end layers (50 mm/s each); bonds break mostly in tension.",
    "seed": 11,
    "materials": {"wood": {"youngs_modulus": 15e9, "poisson_ratio": 0.25, "density": 1304}},
    "interactions": [{"materials": ["wood", "wood"], "friction": 0.5, "rolling_friction": 0.5, "restitution": 0.5}],
    "particles": {"material": "wood", "inline": spheres},
    "contact": {"model": "hertz_mindlin"},
    "bond": {
        "model": "timoshenko_beam",
        "contact_radius_multiplier": 1.2,
        "params": {"youngs_modulus": 0.55e9, "poisson_ratio": 0.3,
                   "compressive_strength": 70e6, "tensile_strength": 35e6, "shear_strength": 15e6,
                   "compressive_cov": 0.8, "tensile_cov": 0.8, "shear_cov": 0.8,
                   "damping": {"type": "stiffness_proportional", "ratio": 0.1}},
    },
    "stop": {"end_time": 0.006},
    "output": {"vtk_frames": 30, "force_samples": 600},
}
out = Path(__file__).resolve().parent.parent / "bonded_pull.json"
out.write_text(json.dumps(scenario, indent=1) + "\n")
print(f"wrote {out} ({len(spheres)} spheres)")
