#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Which Table 4 pellets can the bonded packing fit in strength at all? (docs/calibration.md)

For a parameter set to put both simulated peak stresses inside ±1σ of a pellet's Table 4 row,
the simulated diametrical-to-uniaxial strength ratio must lie in
  [(μ_d − σ_d)/(μ_u + σ_u), (μ_d + σ_d)/(μ_u − σ_u)].
This script writes that interval for each pellet beside the ratios the 961 packing has given:
every point of the committed studies (docs/calibration/studies/*_{uniaxial,diametrical}.csv,
paired by their varied values, mean over seeds) and every calibration evaluation
(docs/calibration/*_history.csv and the kept runs of calibrations in progress). Output:
docs/calibration/strength_ratio.md.
"""
import collections
import csv
import json
import pathlib
import statistics

root = pathlib.Path(__file__).resolve().parent.parent
cal = root / "docs" / "calibration"
table4 = json.loads((root / "data" / "paper_tables.json").read_text())["table4_experiments"]


def study_points():
    """(study, varied values, ratio, seeds) for every point run in both tests."""
    points = []
    for uni in sorted((cal / "studies").glob("*_uniaxial.csv")):
        dia = uni.with_name(uni.name.replace("_uniaxial.csv", "_diametrical.csv"))
        if not dia.exists():
            continue
        means = []
        for f in (uni, dia):
            rows = list(csv.DictReader(f.open()))
            if not rows:
                break
            keys = list(rows[0].keys())
            varied = keys[keys.index("label") + 1:keys.index("seed")]
            groups = collections.defaultdict(list)
            for r in rows:
                if r.get("peak_stress_Pa"):
                    groups[tuple((k, r[k]) for k in varied)].append(float(r["peak_stress_Pa"]))
            means.append(groups)
        if len(means) != 2:
            continue
        for point, stresses in means[0].items():
            if point in means[1]:
                ratio = statistics.mean(means[1][point]) / statistics.mean(stresses)
                points.append((uni.name[:-len("_uniaxial.csv")], point, ratio,
                               min(len(stresses), len(means[1][point]))))
    return points


def calibration_points():
    """(calibration, evaluation, ratio) from the committed histories."""
    points = []
    for f in sorted(cal.glob("*_history.csv")):
        for r in csv.DictReader(f.open()):
            u, d = r.get("uniaxial_peak_stress_mean_Pa"), r.get("diametrical_peak_stress_mean_Pa")
            if u and d:
                points.append((f.name[:-len("_history.csv")], r["evaluation"], float(d) / float(u)))
    return points


def main():
    studies, calibrations = study_points(), calibration_points()
    # The calibrations are all on the 961 packing; the studies name theirs (tmw_961_…, tmw_2202_…).
    ratios = [p[2] for p in studies if "_961_" in p[0]] + [p[2] for p in calibrations]
    lo, hi = min(ratios), max(ratios)
    lines = ["# Diametrical-to-uniaxial strength ratio: what the 961 packing gives, what Table 4 "
             "allows", "",
             "Written by `scripts/strength_ratio_range.py`. A pellet's two simulated peak "
             "stresses can both lie inside ±1σ of Table 4 only if the simulated ratio "
             "σ_f,dia/σ_f,uni lies in [(μ_d − σ_d)/(μ_u + σ_u), (μ_d + σ_d)/(μ_u − σ_u)].", "",
             f"Simulated on the 961 packing: {lo:.3f} to {hi:.3f} over "
             f"{sum('_961_' in p[0] for p in studies)} study points and {len(calibrations)} "
             "calibration evaluations (below; the 2202 packing's points are listed too, not "
             "counted).", "",
             "| pellet | Table 4 ratio μ_d/μ_u | interval allowed by ±1σ | the packing's range reaches it |",
             "|---|---|---|---|"]
    for e in table4:
        (mu, su), (md, sd) = e["uniaxial"]["stress_MPa"], e["diametrical"]["stress_MPa"]
        a, b = (md - sd) / (mu + su), (md + sd) / (mu - su)
        reach = "yes" if b >= lo and a <= hi else f"no: needs ≤ {b:.3f}"
        lines.append(f"| {e['code']} | {md / mu:.2f} | {a:.3f} – {b:.3f} | {reach} |")
    lines += ["", "## Every point", "", "| source | point | ratio | seeds |", "|---|---|---|---|"]
    for name, point, ratio, n in sorted(studies, key=lambda p: p[2]):
        label = ", ".join(f"{k} {v}" for k, v in point)
        lines.append(f"| study {name} | {label} | {ratio:.3f} | {n} |")
    for name, ev, ratio in sorted(calibrations, key=lambda p: p[2]):
        lines.append(f"| calibration {name} | evaluation {ev} | {ratio:.3f} | 3 |")
    (cal / "strength_ratio.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines[:16 + len(table4)]))


if __name__ == "__main__":
    main()
