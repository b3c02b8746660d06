#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Cross-run figures in the style of the paper's Figs. 9-13, drawn with gnuplot as PNG and SVG.

Used by scripts/reproduction_study.py and scripts/collect_studies.py; also a command line over
any sweep.csv (one row per run, as `pelletdem sweep` writes it):

    cross_run_figures.py scatter OUT_STEM --x coordination_number --y peak_stress_Pa \\
        --group test A.csv:uniaxial B.csv:diametrical
    cross_run_figures.py modes OUT_STEM LABEL=FILE.csv ...

`scatter`: one marker per run, grouped, each group's least-squares line y = a + b x with its R²
in the legend; `modes`: the shares of tension, compression and shear among the bonds broken at
the peak, as bars per label (mean over the file's finished runs). Legends sit below the axes,
never on the data.
"""
import argparse
import csv
import math
import pathlib
import subprocess
import tempfile

LABELS = {"coordination_number": "coordination number CN (bonds/particle)",
          "porosity_pct": "porosity (%)",
          "peak_stress_Pa": "stress at failure (MPa)",
          "strain_at_peak": "strain at failure (-)",
          "youngs_modulus_Pa": "Young's modulus (MPa)"}
SCALE = {"peak_stress_Pa": 1e-6, "youngs_modulus_Pa": 1e-6}


def quoted(text):
    """A gnuplot single-quoted string."""
    return "'" + str(text).replace("'", "''") + "'"


def linear_fit(points):
    """(a, b, R²) of y = a + b x by least squares; None with fewer than 3 distinct x."""
    if len({x for x, _ in points}) < 3:
        return None
    n = len(points)
    mx = sum(x for x, _ in points) / n
    my = sum(y for _, y in points) / n
    sxx = sum((x - mx) ** 2 for x, _ in points)
    sxy = sum((x - mx) * (y - my) for x, y in points)
    syy = sum((y - my) ** 2 for _, y in points)
    b = sxy / sxx
    r2 = (sxy * sxy) / (sxx * syy) if syy > 0 else 1.0
    return my - b * mx, b, r2


def run_gnuplot(script_body, out_stem, size="860,560"):
    """Draws the same script as out_stem.png and out_stem.svg; returns the files written."""
    out_stem = pathlib.Path(out_stem)
    written = []
    for terminal, ext in ((f"pngcairo size {size} noenhanced", "png"),
                          (f"svg size {size} noenhanced dynamic", "svg")):
        target = out_stem.with_suffix("." + ext)
        script = f"set terminal {terminal}\nset output {quoted(target)}\n{script_body}\n"
        if subprocess.run(["gnuplot"], input=script, text=True).returncode == 0:
            written.append(target)
    return written


def scatter(groups, x_key, y_key, out_stem, title=""):
    """groups: {name: [(x, y), ...]} in the sweep's units; y scaled to the figure's unit."""
    scale = SCALE.get(y_key, 1.0)
    with tempfile.TemporaryDirectory() as tmp:
        terms, fits = [], []
        for k, (name, pts) in enumerate(groups.items()):
            pts = [(x, y * scale) for x, y in pts if math.isfinite(x) and math.isfinite(y)]
            if not pts:
                continue
            data = pathlib.Path(tmp) / f"g{k}.dat"
            data.write_text("".join(f"{x:.10g} {y:.10g}\n" for x, y in pts))
            colour = k + 1
            terms.append(f"{quoted(data)} using 1:2 with points pt {5 + 2 * (k % 3)} ps 1.4 "
                         f"lc {colour} title {quoted(f'{name} ({len(pts)} runs)')}")
            fit = linear_fit(pts)
            if fit:
                a, b, r2 = fit
                lo, hi = min(x for x, _ in pts), max(x for x, _ in pts)
                terms.append(f"(x >= {lo} && x <= {hi} ? {a:.10g} + {b:.10g}*x : 1/0) with lines "
                             f"lw 2 lc {colour} title "
                             f"{quoted(f'{name}: y = {a:.3g} + {b:.3g} x, R² = {r2:.3f}')}")
                fits.append((name, a, b, r2))
        if not terms:
            return [], fits
        body = (f"set title {quoted(title)}\nset xlabel {quoted(LABELS.get(x_key, x_key))}\n"
                f"set ylabel {quoted(LABELS.get(y_key, y_key))}\nset grid\n"
                "set key outside below center horizontal maxcols 2\nset offsets graph 0.05, graph 0.05, "
                "graph 0.1, graph 0.05\nset samples 200\nplot " + ", ".join(terms))
        return run_gnuplot(body, out_stem), fits


def mode_shares(rows):
    """Mean shares (tension, compression, shear) of the bonds broken at the peak."""
    shares = []
    for r in rows:
        total = float(r.get("bonds_broken_at_peak") or 0)
        if total > 0:
            shares.append([float(r[f"broken_at_peak_{m}"]) / total
                           for m in ("tension", "compression", "shear")])
    if not shares:
        return None
    return [sum(s[k] for s in shares) / len(shares) for k in range(3)]


def mode_bars(bars, out_stem, title=""):
    """bars: {label: (tension, compression, shear) shares}: clustered bars per label."""
    with tempfile.TemporaryDirectory() as tmp:
        data = pathlib.Path(tmp) / "modes.dat"
        # A data file's text column is double-quoted (single quotes are not a column there).
        data.write_text("".join(f"\"{label.replace(chr(34), chr(39))}\" {t:.6f} {c:.6f} {s:.6f}\n"
                                for label, (t, c, s) in bars.items()))
        body = (f"set title {quoted(title)}\nset ylabel 'share of the bonds broken at the peak'\n"
                "set yrange [0:1]\nset grid ytics\nset style data histograms\n"
                "set style histogram clustered gap 1\nset style fill solid 0.8 border -1\n"
                "set key outside below center horizontal\nset xtics rotate by -20\n"
                f"plot {quoted(data)} using 2:xtic(1) title 'tension', '' using 3 title "
                "'compression', '' using 4 title 'shear'")
        return run_gnuplot(body, out_stem)


def finished(rows):
    return [r for r in rows if r.get("status") in ("failure", "no_failure")]


def read_csv(path):
    with open(path, newline="") as f:
        return finished(list(csv.DictReader(f)))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="kind", required=True)
    sc = sub.add_parser("scatter")
    sc.add_argument("out_stem")
    sc.add_argument("--x", default="coordination_number")
    sc.add_argument("--y", default="peak_stress_Pa")
    sc.add_argument("--title", default="")
    sc.add_argument("files", nargs="+", help="FILE.csv:GROUP")
    mo = sub.add_parser("modes")
    mo.add_argument("out_stem")
    mo.add_argument("--title", default="")
    mo.add_argument("files", nargs="+", help="LABEL=FILE.csv")
    args = ap.parse_args()
    if args.kind == "scatter":
        groups = {}
        for spec in args.files:
            path, _, group = spec.rpartition(":")
            groups.setdefault(group, []).extend(
                (float(r[args.x]), float(r[args.y])) for r in read_csv(path))
        written, fits = scatter(groups, args.x, args.y, args.out_stem, args.title)
        for name, a, b, r2 in fits:
            print(f"{name}: y = {a:.4g} + {b:.4g} x, R² = {r2:.4f}")
    else:
        bars = {}
        for spec in args.files:
            label, _, path = spec.partition("=")
            shares = mode_shares(read_csv(path))
            if shares:
                bars[label] = shares
        written = mode_bars(bars, args.out_stem, args.title)
    for w in written:
        print(f"wrote {w}")
    if not written:
        raise SystemExit("cross_run_figures: nothing drawn (no finished runs, or no gnuplot)")


if __name__ == "__main__":
    main()
