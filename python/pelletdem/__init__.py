# SPDX-License-Identifier: MIT
"""pelletdem from Python: run scenarios and sweeps, read a run's outputs as NumPy arrays.

    import pelletdem
    run = pelletdem.run("scenarios/paper/tmw_961_uniaxial_crm1.2.json", out="out/tmw961")
    print(run.summary["peak_stress_Pa"], run.summary["strain_at_peak"])
    curve = run.curve                      # NumPy structured array: curve["strain"], ...
    plt.plot(curve["strain"], curve["stress_Pa"] / 1e6)

A scenario is a file path or a dict (relative paths in a dict start at `base_dir`). Every
run writes the same directory `pelletdem run` writes (README "Outputs"); `read_run(dir)` reads
any finished run back. Input errors raise ValueError naming the JSON pointer, an unstable run
RuntimeError (its summary.json says where and why), a failed write OSError.
"""
import csv
import json
import math
import os
import pathlib
import shutil
import subprocess

import numpy as np

from . import _pelletdem

__all__ = ["run", "validate", "read_run", "read_table", "sweep", "Run", "cli_path"]


# Columns that are text even where every value looks like a number (a run's hash can be digits).
_TEXT_COLUMNS = {"run", "label", "status", "stop_reason", "error", "modes", "name"}


def _float_or_none(text):
    if text == "":
        return math.nan
    try:
        return float(text)
    except ValueError:
        return None


def read_table(path):
    """A pelletdem CSV as a NumPy structured array: a column of numbers (empty: NaN) as float64,
    any other column as text; the names are the CSV's (units in them, SI)."""
    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.reader(f)
        names = next(reader)
        rows = list(reader)
    columns = list(zip(*rows)) if rows else [() for _ in names]
    fields, values = [], []
    for name, col in zip(names, columns):
        numbers = None if name in _TEXT_COLUMNS else [_float_or_none(v) for v in col]
        if numbers is not None and all(v is not None for v in numbers):
            fields.append((name, "f8"))
            values.append(numbers)
        else:
            fields.append((name, "U{}".format(max([1] + [len(v) for v in col]))))
            values.append(list(col))
    table = np.empty(len(rows), dtype=fields)
    for (name, _), col in zip(fields, values):
        table[name] = col
    return table


class Run:
    """A run's output directory, read lazily: summary (dict), and the tables as NumPy
    structured arrays with the CSV's column names (units in the names, SI)."""

    def __init__(self, directory):
        self.directory = pathlib.Path(directory)
        summary = self.directory / "summary.json"
        if not summary.is_file():
            raise FileNotFoundError(f"{self.directory} holds no summary.json of a finished run")
        self.summary = json.loads(summary.read_text())

    def table(self, name):
        """`name`.csv of the run (curve, forces, breaks, fragments, impact) as a structured
        array, or None when the run did not write it."""
        path = self.directory / f"{name}.csv"
        return read_table(path) if path.is_file() else None

    curve = property(lambda self: self.table("curve"), doc="curve.csv (compression)")
    forces = property(lambda self: self.table("forces"), doc="forces.csv")
    breaks = property(lambda self: self.table("breaks"), doc="breaks.csv (bonded runs)")
    fragments = property(lambda self: self.table("fragments"), doc="fragments.csv")
    impact = property(lambda self: self.table("impact"), doc="impact.csv (impact runs)")

    def __repr__(self):
        return (f"pelletdem.Run({str(self.directory)!r}: {self.summary.get('status')}, "
                f"{self.summary.get('steps')} steps)")


def _scenario_args(scenario, base_dir):
    if isinstance(scenario, dict):
        return json.dumps(scenario), "", str(base_dir or os.getcwd())
    path = pathlib.Path(scenario)
    if not path.is_file():
        raise FileNotFoundError(f"no scenario file {path}")
    return "", str(path), ""


def run(scenario, out=None, threads=1, overwrite=False, progress=True, base_dir=None,
        on_progress=None, progress_interval=2.0):
    """Runs a scenario (file path or dict) into `out` (default out/<name>) and returns its Run.

    `progress`: the progress lines of `pelletdem run` on stdout. `on_progress(dict)`: called
    every `progress_interval` wall seconds with what progress.json holds (step, time, fraction,
    ETA, the protocol's results so far). Ctrl-C, or an exception raised by `on_progress`, stops
    the run after its step as Ctrl-C stops `pelletdem run` (outputs, a summary with status
    "interrupted" and checkpoint.bin written: `pelletdem run --resume DIR` continues it) and is
    raised when it has stopped."""
    text, file, base = _scenario_args(scenario, base_dir)
    callback = (lambda t: on_progress(json.loads(t))) if on_progress is not None else None
    summary = json.loads(_pelletdem.run(text, file, base, str(out or ""), int(threads),
                                        bool(overwrite), not progress, callback,
                                        float(progress_interval)))
    return Run(summary["output_directory"])


def validate(scenario, base_dir=None):
    """Checks a scenario as `pelletdem validate` does (schema, plugins, run plan); raises
    ValueError naming the JSON pointer of the first problem."""
    text, file, base = _scenario_args(scenario, base_dir)
    _pelletdem.validate(text, file, base)


def read_run(directory):
    """The Run of a finished run's directory."""
    return Run(directory)


def cli_path():
    """The `pelletdem` command line this module belongs to (PELLETDEM_CLI overrides)."""
    candidates = [os.environ.get("PELLETDEM_CLI")]
    here = pathlib.Path(__file__).resolve().parent
    candidates.append(here.parents[3] / "bin" / "pelletdem" if len(here.parents) > 3 else None)
    try:
        from ._build_info import CLI  # the build tree's binary
        candidates.append(CLI)
    except ImportError:
        pass
    candidates.append(shutil.which("pelletdem"))
    for c in candidates:
        if c and os.access(str(c), os.X_OK) and pathlib.Path(c).is_file():
            return str(c)
    raise FileNotFoundError("no pelletdem command line found (set PELLETDEM_CLI)")


def sweep(sweep_file, out, jobs=1, threads=1, reuse=(), quiet=True):
    """Runs `pelletdem sweep` (parallel, resumable; README "Sweeps") and returns its sweep.csv
    as a structured array; each run's directory is out/runs/<hash> (read_run)."""
    cmd = [cli_path(), "sweep", str(sweep_file), "--out", str(out), "--jobs", str(jobs),
           "--threads", str(threads)]
    for r in reuse:
        cmd += ["--reuse", str(r)]
    if quiet:
        cmd.append("--quiet")
    result = subprocess.run(cmd, capture_output=quiet, text=True)
    if result.returncode != 0:
        raise RuntimeError(f"pelletdem sweep exited with {result.returncode}: "
                           f"{(result.stderr or '').strip()}")
    return read_table(pathlib.Path(out) / "sweep.csv")
