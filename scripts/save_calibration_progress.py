#!/usr/bin/env python3
"""Keeps the finished runs of unfinished calibrations for a later session on another machine.

A calibration of one pellet takes longer than a working session on 2 cores. This copies, for
every finished run under out/calibration/<name>/runs/<hash>/ (summary status failure or
no_failure), its summary.json and scenario.json into docs/calibration/progress/<name>/runs/<hash>/
(about 15 kB a run; the curves stay behind). `make calibrate-all` passes that directory to
`pelletdem calibrate --reuse`, which takes a run whose resolved scenario has the same hash
instead of running it again, so the optimiser replays its path and goes on where it stopped.
A calibration that finished (calibration.json written) is skipped: its results are collected
into docs/calibration/ by collect_calibration.py instead.

usage: scripts/save_calibration_progress.py [--out out/calibration] [--to docs/calibration/progress]
       [--scenarios scenarios/calibration]
"""
import argparse
import json
import pathlib
import shutil
import sys


def finished(summary: pathlib.Path) -> bool:
    try:
        return json.loads(summary.read_text()).get("status") in ("failure", "no_failure")
    except (OSError, ValueError):
        return False


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/calibration", help="calibration output directories")
    ap.add_argument("--to", default="docs/calibration/progress", help="where the runs are kept")
    ap.add_argument("--scenarios", default="scenarios/calibration",
                    help="the calibration files: only their output directories are kept")
    args = ap.parse_args()
    out, to = pathlib.Path(args.out), pathlib.Path(args.to)
    if not out.is_dir():
        print(f"save_calibration_progress: {out} does not exist", file=sys.stderr)
        return 1
    for cal in sorted(p for p in out.iterdir() if p.is_dir()):
        if (cal / "calibration.json").is_file() or not (pathlib.Path(args.scenarios) / f"{cal.name}.json").is_file():
            continue
        kept = 0
        for run in sorted((cal / "runs").glob("*/summary.json")):
            if not finished(run):
                continue
            target = to / cal.name / "runs" / run.parent.name
            target.mkdir(parents=True, exist_ok=True)
            for name in ("summary.json", "scenario.json"):
                if (run.parent / name).is_file():
                    shutil.copy2(run.parent / name, target / name)
            kept += 1
        if kept:
            # The marker that makes it a calibration directory for --reuse.
            shutil.copy2(cal / "pelletdem_calibration.manifest",
                         to / cal.name / "pelletdem_calibration.manifest")
            # The evaluations so far, for docs/calibration_results.md (collect_calibration.py).
            if (cal / "history.csv").is_file():
                shutil.copy2(cal / "history.csv", to / cal.name / "history.csv")
            print(f"{cal.name}: {kept} finished runs kept in {to / cal.name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
