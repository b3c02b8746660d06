#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The Vogel-Peukert fit of scripts/impact_breakage_study.py recovers a known master curve:
640 seeded Bernoulli outcomes drawn from P = 1 - exp(-f x k (W - W_min)) with f = 0.5 kg/(J m),
W_min = 150 J/kg, x = 6 mm; the true values lie inside the 95 % profile intervals and the
estimates within 20 %; a set with no unbroken run cannot be fitted (None, not a made-up curve)."""
import importlib.util
import math
import random
import sys

spec = importlib.util.spec_from_file_location("study", sys.argv[1])
study = importlib.util.module_from_spec(spec)
spec.loader.exec_module(study)

f_true, w_true, xk = 0.5, 150.0, 6e-3
rng = random.Random(1)
runs = []
for v in (10, 15, 20, 25, 30, 35, 40, 50):
    w = 0.5 * v * v
    for _ in range(80):
        runs.append((w, rng.random() < study.probability(w, f_true, w_true, xk)))
f, w_min, ll, f_ci, w_ci = study.fit(runs, xk)
errors = []
if not (f_ci[0] <= f_true <= f_ci[1]):
    errors.append(f"f_Mat interval {f_ci} misses {f_true}")
if not (w_ci[0] <= w_true <= w_ci[1]):
    errors.append(f"W_min interval {w_ci} misses {w_true}")
if abs(f / f_true - 1) > 0.2 or abs(w_min / w_true - 1) > 0.2:
    errors.append(f"estimates f = {f}, W_min = {w_min}")
if not ll > study.log_likelihood(runs, f_true * 1.5, w_true, xk):
    errors.append("the optimum is not better than a wrong f")
if study.fit([(w, True) for w, _ in runs], xk) is not None:
    errors.append("an all-broken set was fitted")
if errors:
    print("\n".join(errors))
    sys.exit(1)
print(f"fit f = {f:.3f} {f_ci}, W_min = {w_min:.1f} {w_ci}")
