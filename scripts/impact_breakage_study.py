#!/usr/bin/env python3
"""Breakage-probability curve of an impact sweep (docs/impact.md).

Reads the sweep.csv of `pelletdem sweep scenarios/studies/tmw_961_impact_breakage.json`, and
per orientation and impact speed counts the broken runs (summary status "failure": the largest
fragment holds less than broken_largest_fraction of the mass), the mean damage and fines
fractions; fits the Vogel & Peukert (2003) master curve

    P = 1 - exp(-f_Mat * x * k * (W_m,kin - W_m,min))   (W_m,kin > W_m,min, else 0)

by maximum likelihood over the individual runs (each broken or not: a Bernoulli outcome), per
orientation and over all runs, with 95 % profile-likelihood intervals (2 dlogL <= 3.841), and
writes the tables (docs/impact/breakage.csv, breakage_fit.csv, the Markdown tables printed for
docs/impact.md) and the plot docs/impact/breakage_curve.png (gnuplot). Pure Python: no NumPy.

Usage: scripts/impact_breakage_study.py [SWEEP_CSV] [--size M] [--impacts K]
"""
import argparse
import csv
import math
import os
import subprocess
import sys
from collections import defaultdict

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def probability(w, f, w_min, xk):
    return 1.0 - math.exp(-f * xk * (w - w_min)) if w > w_min else 0.0


def log_likelihood(runs, f, w_min, xk):
    total = 0.0
    for w, broken in runs:
        if w <= w_min:
            if broken:
                return -math.inf
            continue
        a = f * xk * (w - w_min)
        if broken:
            total += math.log(-math.expm1(-a)) if a > 0 else -math.inf
        else:
            total += -a
    return total


def best_f(runs, w_min, xk):
    """The f maximising the (concave in f) log-likelihood at this W_min: golden section in log f."""
    if not any(b for _, b in runs):
        return 0.0, 0.0
    lo, hi = math.log(1e-12), math.log(1e3)  # kg/(J m): far beyond any material's f_Mat
    g = (math.sqrt(5) - 1) / 2
    a, b = lo, hi
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = log_likelihood(runs, math.exp(c), w_min, xk), log_likelihood(runs, math.exp(d), w_min, xk)
    for _ in range(200):
        if fc < fd:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = log_likelihood(runs, math.exp(d), w_min, xk)
        else:
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = log_likelihood(runs, math.exp(c), w_min, xk)
    f = math.exp(0.5 * (a + b))
    return f, log_likelihood(runs, f, w_min, xk)


def fit(runs, xk, grid=200):
    """ML fit: (f, w_min, logL, f_interval, w_min_interval) or None if it cannot be fitted."""
    broken_w = [w for w, b in runs if b]
    if not broken_w or all(b for _, b in runs):
        return None
    upper = min(broken_w)  # W_min must lie below every broken run's energy
    w_grid = [upper * (k / grid) for k in range(grid)]
    profile = []
    for w_min in w_grid:
        f, ll = best_f(runs, w_min, xk)
        profile.append((w_min, f, ll))
    w_min, f, ll = max(profile, key=lambda p: p[2])
    cut = ll - 3.841 / 2.0
    inside = [p for p in profile if p[2] >= cut]
    w_interval = (min(p[0] for p in inside), max(p[0] for p in inside))
    # f's profile: maximise over W_min for each f on a log grid around the optimum.
    f_inside = []
    for k in range(-100, 101):
        fk = f * math.exp(k * 0.03)  # 0.05-20 times the optimum
        ll_k = max(log_likelihood(runs, fk, wm, xk) for wm in w_grid)
        if ll_k >= cut:
            f_inside.append(fk)
    f_interval = (min(f_inside), max(f_inside)) if f_inside else (f, f)
    return f, w_min, ll, f_interval, w_interval


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("sweep_csv", nargs="?",
                    default=os.path.join(ROOT, "out/studies/tmw_961_impact_breakage/sweep.csv"))
    ap.add_argument("--size", type=float, default=6e-3,
                    help="particle size x of the master curve, m (the pellet diameter)")
    ap.add_argument("--impacts", type=int, default=1, help="number of impacts k")
    ap.add_argument("--out", default=os.path.join(ROOT, "docs/impact"))
    args = ap.parse_args()
    xk = args.size * args.impacts

    rows = list(csv.DictReader(open(args.sweep_csv)))
    groups = defaultdict(list)
    skipped = 0
    for r in rows:
        if r["status"] not in ("failure", "no_failure"):
            skipped += 1
            continue
        groups[(r["orientation"], float(r["impact_velocity_m_per_s"]))].append(r)
    if skipped:
        print(f"warning: {skipped} runs without a result (status not failure/no_failure) left out",
              file=sys.stderr)
    os.makedirs(args.out, exist_ok=True)
    table = os.path.join(args.out, "breakage.csv")
    with open(table, "w") as out:
        out.write("orientation,impact_velocity_m_per_s,mass_specific_energy_J_per_kg,runs,broken,"
                  "breakage_probability,damage_fraction_mean,fines_mass_fraction_mean,"
                  "largest_fragment_mass_fraction_mean,max_contact_force_N_mean,"
                  "restitution_largest_fragment_mean\n")
        for (o, v), rs in sorted(groups.items()):
            n = len(rs)
            broken = sum(r["status"] == "failure" for r in rs)
            mean = lambda key: sum(float(r[key]) for r in rs) / n
            out.write(f"{o},{v:g},{0.5 * v * v:.6g},{n},{broken},{broken / n:.4g},"
                      f"{mean('damage_fraction'):.4g},{mean('fines_mass_fraction'):.4g},"
                      f"{mean('largest_fragment_mass_fraction'):.4g},"
                      f"{mean('max_contact_force_N'):.4g},{mean('restitution_largest_fragment'):.4g}\n")
    orientations = sorted({o for o, _ in groups})
    fits = {}
    for o in orientations + ["all"]:
        runs = [(0.5 * v * v, r["status"] == "failure")
                for (oo, v), rs in groups.items() if o in ("all", oo) for r in rs]
        fits[o] = (fit(runs, xk), len(runs))
    with open(os.path.join(args.out, "breakage_fit.csv"), "w") as out:
        out.write("orientation,runs,f_mat_kg_per_J_m,f_mat_low,f_mat_high,w_min_J_per_kg,"
                  "w_min_low,w_min_high,log_likelihood\n")
        for o, (fr, n) in fits.items():
            if fr is None:
                out.write(f"{o},{n},,,,,,,\n")
                continue
            f, w, ll, fi, wi = fr
            out.write(f"{o},{n},{f:.5g},{fi[0]:.5g},{fi[1]:.5g},{w:.5g},{wi[0]:.5g},{wi[1]:.5g},"
                      f"{ll:.5g}\n")
    # Markdown tables for docs/impact.md.
    print("| orientation | v (m/s) | W_m,kin (J/kg) | runs | broken | P | damage | fines < sieve |"
          " largest fragment | max force (N) | restitution |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for line in list(csv.reader(open(table)))[1:]:
        print("| " + " | ".join(line) + " |")
    print()
    print("| orientation | runs | f_Mat (kg/(J·m)) [95 %] | W_m,min (J/kg) [95 %] |")
    print("|---|---|---|---|")
    for o, (fr, n) in fits.items():
        if fr is None:
            print(f"| {o} | {n} | not fitted (no broken or no unbroken run) | |")
        else:
            f, w, ll, fi, wi = fr
            print(f"| {o} | {n} | {f:.3g} [{fi[0]:.3g}, {fi[1]:.3g}] | {w:.4g} [{wi[0]:.4g}, {wi[1]:.4g}] |")
    plot(args.out, table, fits, orientations, xk)


def plot(out_dir, table, fits, orientations, xk):
    png = os.path.join(out_dir, "breakage_curve.png")
    series, curves = [], []
    styles = {"axial": 7, "lateral": 5, "random": 9}
    colours = {"axial": "#1f77b4", "lateral": "#2ca02c", "random": "#d62728", "all": "#000000"}
    for o in orientations:
        series.append(f"'{table}' using (strcol(1) eq '{o}' ? $3 : 1/0):6 with points pt {styles.get(o, 7)} "
                      f"ps 1.6 lc rgb '{colours.get(o, '#7f7f7f')}' title '{o} (runs)'")
    for o, (fr, _) in fits.items():
        if fr is None:
            continue
        f, w, *_ = fr
        dash = "dt 2 " if o == "all" else ""
        curves.append(f"(x > {w} ? 1 - exp(-{f} * {xk} * (x - {w})) : 0) with lines lw 2 {dash}"
                      f"lc rgb '{colours.get(o, '#7f7f7f')}' "
                      f"title 'fit {o} ({f:.3g} kg/(J m), {w:.0f} J/kg)'")
    script = (
        "set terminal pngcairo size 900,600 noenhanced\n"
        f"set output '{png}'\nset datafile separator ','\n"
        "set xlabel 'mass-specific impact energy W_m,kin (J/kg)'\n"
        "set ylabel 'breakage probability'\nset yrange [-0.05:1.05]\nset grid\n"
        "set key bottom right box opaque\nset samples 500\n"
        "plot " + ", ".join(series + curves) + "\n")
    try:
        subprocess.run(["gnuplot"], input=script.encode(), check=True)
    except (OSError, subprocess.CalledProcessError) as e:
        print(f"warning: no plot ({e})", file=sys.stderr)


if __name__ == "__main__":
    main()
