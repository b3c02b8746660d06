#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Loads a compression run's VTK series with Debian's VTK Python reader (python3-vtk9) and
checks what README "VTK output" promises: every .pvd lists files that exist, each frame reads
cleanly, the particle, bond, broken-bond and plate arrays are there with the right sizes, broken
bonds have left the line set, and the plates close.

    vtk_series_check.py PELLETDEM SCENARIO WORKDIR
"""
import json
import pathlib
import subprocess
import sys
import xml.etree.ElementTree as ET

import vtk
from vtk.util.numpy_support import vtk_to_numpy

pelletdem, scenario, work = sys.argv[1], pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3])
work.mkdir(parents=True, exist_ok=True)
def check_run(fmt):
    """Runs the fixture with /output/vtk_format `fmt`, checks every frame, returns the last
    frames' arrays (for the comparison across encodings)."""
    doc = json.loads(scenario.read_text())
    doc["output"] = {"vtk_frames": 6, "force_samples": 50, "vtk_format": fmt}
    doc["stop"] = {"max_wall_time": 3600}
    run_file = work / f"vtk_check_{fmt}.json"
    run_file.write_text(json.dumps(doc))
    out = work / f"vtk_check_{fmt}"
    subprocess.run([pelletdem, "run", str(run_file), "--out", str(out), "--overwrite", "--quiet"],
                   check=True, stdout=subprocess.DEVNULL)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "failure", summary["status"]


    def series(name):
        """The (time, polydata) frames of a .pvd, each read with vtkXMLPolyDataReader."""
        frames = []
        for ds in ET.parse(out / name).getroot().iter("DataSet"):
            f = out / ds.get("file")
            assert f.is_file(), f"{name} lists {f.name}, which is missing"
            reader = vtk.vtkXMLPolyDataReader()
            reader.SetFileName(str(f))
            reader.Update()
            assert reader.GetErrorCode() == 0, f"{f.name}: VTK read error"
            frames.append((float(ds.get("timestep")), reader.GetOutput()))
        assert frames, f"{name} lists no frame"
        return frames


    def array(data, name, components=1):
        a = data.GetArray(name)
        assert a is not None, f"no array {name}"
        assert a.GetNumberOfComponents() == components, f"{name}: {a.GetNumberOfComponents()}"
        return vtk_to_numpy(a)


    # run.pvd: every frame of the four series, as parts 0-3 of one collection.
    parts = {}
    for ds in ET.parse(out / "run.pvd").getroot().iter("DataSet"):
        parts.setdefault(int(ds.get("part")), []).append(ds.get("file"))
    for part, name in enumerate(("particles.pvd", "bonds.pvd", "broken_bonds.pvd", "plates.pvd")):
        listed = [ds.get("file") for ds in ET.parse(out / name).getroot().iter("DataSet")]
        assert parts.get(part) == listed, f"run.pvd part {part} is not {name}"
    particles = series("particles.pvd")
    bonds = series("bonds.pvd")
    broken = series("broken_bonds.pvd")
    plates = series("plates.pvd")
    assert len(particles) == summary["vtk_frames"], (len(particles), summary["vtk_frames"])
    assert len(particles) >= 7, "6 frames asked: at least 7 (step 0 and 6) plus the final state"
    for series_frames in (bonds, broken, plates):
        assert [t for t, _ in series_frames] == [t for t, _ in particles], "series times differ"
    times = [t for t, _ in particles]
    assert times == sorted(times) and times[0] == 0.0, times

    n = summary["particles"]
    modes = list(summary["bonds"]["bonds_broken_by_mode"].keys())
    turned = 0.0  # how far from the identity the most turned sphere got
    for (t, p), (_, b), (_, k), (_, g) in zip(particles, bonds, broken, plates):
        assert p.GetNumberOfPoints() == n
        pd = p.GetPointData()
        for name in ("id", "radius", "mass", "fragment", "debris"):
            assert len(array(pd, name)) == n, name
        for name in ("velocity", "angular_velocity", "force", "torque"):
            assert array(pd, name, 3).shape == (n, 3), name
        assert set(array(pd, "debris")) <= {0, 1}
        q = array(pd, "orientation", 4)
        assert q.shape == (n, 4) and abs((q * q).sum(axis=1) - 1).max() < 1e-12, "not unit"
        if t == 0.0:
            assert (q == [1, 0, 0, 0]).all(), "orientation starts at the identity"
        turned = max(turned, float(1 - q[:, 0].min()))
        # Bonds: only unbroken ones as lines, with ids, loads and the mode ratios.
        lines = b.GetNumberOfLines()
        cd = b.GetCellData()
        state = array(cd, "state")
        assert len(state) == lines and set(state) <= {1, 2}, set(state)
        for name in ("particle_id_first", "particle_id_second", "axial_force_N", "shear_force_N",
                     "twisting_moment_Nm", "bending_moment_first_Nm", "bending_moment_second_Nm"):
            assert len(array(cd, name)) == lines, name
        assert (array(cd, "shear_force_N") >= 0).all()
        for m in modes:
            r = array(cd, "ratio_" + m)
            assert (r <= 1 + 1e-9).all(), f"ratio_{m} of an unbroken bond > 1"  # signed: < 0 in compression
        # Broken bonds: one point each where it broke, up to this frame's time.
        broken_times = array(k.GetPointData(), "break_time_s")
        assert len(broken_times) == k.GetNumberOfPoints()
        assert (broken_times <= t * (1 + 1e-12)).all()
        assert lines + k.GetNumberOfPoints() == summary["bonds"]["bonds_initial"]
        # Plates: two squares with their reaction force.
        assert g.GetNumberOfPolys() == 2 and g.GetNumberOfPoints() == 8
        assert array(g.GetCellData(), "reaction_force_N", 3).shape == (2, 3)

    assert turned > 0, "no sphere turned in the whole run"
    # The last frame is the final state: its broken bonds are every break of breaks.csv.
    assert broken[-1][1].GetNumberOfPoints() == summary["bonds"]["bonds_broken"]
    # The plates close: the gap between the two squares' planes shrinks frame to frame.
    z = [vtk_to_numpy(g.GetPoints().GetData())[:, 2] for _, g in plates]
    gaps = [abs(c[4:].mean() - c[:4].mean()) for c in z]
    assert all(a > b for a, b in zip(gaps, gaps[1:])), gaps

    last = {}
    for label, frames, data in (("particles", particles, "point"), ("bonds", bonds, "cell"),
                                ("broken", broken, "point"), ("plates", plates, "cell")):
        poly = frames[-1][1]
        attrs = poly.GetPointData() if data == "point" else poly.GetCellData()
        for k in range(attrs.GetNumberOfArrays()):
            last[f"{label}/{attrs.GetArrayName(k)}"] = vtk_to_numpy(attrs.GetArray(k)).copy()
        last[f"{label}/points"] = vtk_to_numpy(poly.GetPoints().GetData()).copy() \
            if poly.GetNumberOfPoints() else None
    return len(particles), last


frames, ascii = check_run("ascii")
for fmt in ("binary", "base64"):
    n, other = check_run(fmt)
    assert n == frames, (fmt, n, frames)
    assert ascii.keys() == other.keys(), (fmt, set(ascii) ^ set(other))
    for key, value in ascii.items():
        same = (value is None and other[key] is None) or \
            (value is not None and other[key] is not None and (value == other[key]).all())
        assert same, f"{fmt}: {key} differs from the ascii frame"
print(f"vtk_series_check: {frames} frames of 4 series in ascii, binary and base64 read with VTK "
      f"{vtk.vtkVersion.GetVTKVersion()}, the same arrays bit for bit: all checks passed")
