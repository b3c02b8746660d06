#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""scripts/cross_run_figures.py: the least-squares fit and R² it prints in the legend are right
(an exact line gives its own slope and intercept and R² = 1; a known noisy set gives the
textbook values), its figures come out as PNG and SVG with the legend below the axes, and the
mode shares are the means over the finished runs.

    cross_run_figures_check.py SCRIPTS_DIR WORK_DIR
"""
import math
import pathlib
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, sys.argv[1])
import cross_run_figures as xr  # noqa: E402

work = pathlib.Path(sys.argv[2])
work.mkdir(parents=True, exist_ok=True)

# An exact line: y = 2 + 3 x.
a, b, r2 = xr.linear_fit([(x, 2 + 3 * x) for x in (1.0, 2.0, 4.0, 5.0)])
assert math.isclose(a, 2) and math.isclose(b, 3) and math.isclose(r2, 1), (a, b, r2)
# Anscombe's first set: y = 3.0001 + 0.5001 x, R² = 0.6665 (Anscombe 1973).
xs = [10, 8, 13, 9, 11, 14, 6, 4, 12, 7, 5]
ys = [8.04, 6.95, 7.58, 8.81, 8.33, 9.96, 7.24, 4.26, 10.84, 4.82, 5.68]
a, b, r2 = xr.linear_fit(list(zip(xs, ys)))
assert abs(a - 3.0001) < 1e-3 and abs(b - 0.5001) < 1e-3 and abs(r2 - 0.6665) < 1e-3, (a, b, r2)
# Fewer than three distinct x: no fit (two packings give no line).
assert xr.linear_fit([(1, 1), (1, 2), (2, 3)]) is None

groups = {"uniaxial": [(3.1, 2e6), (3.7, 7e6), (4.3, 11.5e6)],
          "diametrical": [(3.1, 2.8e6), (3.7, 8.8e6), (4.3, 9e6)]}
written, fits = xr.scatter(groups, "coordination_number", "peak_stress_Pa", work / "cn", "t")
assert {w.suffix for w in written} == {".png", ".svg"}, written
assert [f[0] for f in fits] == ["uniaxial", "diametrical"]
svg = (work / "cn.svg").read_text()
assert "R² = " in svg and "uniaxial (3 runs)" in svg
rows = [{"status": "failure", "bonds_broken_at_peak": "10", "broken_at_peak_tension": "5",
         "broken_at_peak_compression": "3", "broken_at_peak_shear": "2"},
        {"status": "failure", "bonds_broken_at_peak": "4", "broken_at_peak_tension": "4",
         "broken_at_peak_compression": "0", "broken_at_peak_shear": "0"},
        {"status": "not_run", "bonds_broken_at_peak": "", "broken_at_peak_tension": "",
         "broken_at_peak_compression": "", "broken_at_peak_shear": ""}]
shares = xr.mode_shares(xr.finished(rows))
assert all(math.isclose(s, e) for s, e in zip(shares, (0.75, 0.15, 0.10))), shares
written = xr.mode_bars({"961 uniaxial": shares}, work / "modes", "t")
assert {w.suffix for w in written} == {".png", ".svg"}, written
assert "961 uniaxial" in (work / "modes.svg").read_text()
print("cross_run_figures_check: all checks passed")
