#!/usr/bin/env pvpython
# SPDX-License-Identifier: MIT
"""Opens a pelletdem run's VTK series in ParaView: spheres as glyphs scaled by their radius and
coloured by fragment, unbroken bonds as lines coloured by state, broken bonds as points where
they broke (coloured by break time), the plates as translucent squares.

    pvpython scripts/paraview_open_run.py RUN_DIR [--screenshot FILE.png] [--time T]
    paraview --script=scripts/paraview_open_run.py   (then RUN_DIR from PELLETDEM_RUN)

With --screenshot it renders the frame at time T (default: the last) to a PNG and exits
(works headless with pvbatch).
"""
import argparse
import os
import sys

from paraview.simple import (ColorBy, GetActiveCamera, GetActiveViewOrCreate, GetAnimationScene,
                             Glyph, PVDReader, Render, ResetCamera, SaveScreenshot, Show)

parser = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("run_dir", nargs="?", default=os.environ.get("PELLETDEM_RUN", ""))
parser.add_argument("--screenshot", help="render to this PNG and exit")
parser.add_argument("--time", type=float, help="the frame time, s (default: the last frame)")
args = parser.parse_args()
if not args.run_dir or not os.path.isfile(os.path.join(args.run_dir, "particles.pvd")):
    sys.exit(f"paraview_open_run: '{args.run_dir}' holds no particles.pvd of a pelletdem run")

view = GetActiveViewOrCreate("RenderView")


def series(name):
    path = os.path.join(args.run_dir, name)
    return PVDReader(FileName=path) if os.path.isfile(path) else None


particles = series("particles.pvd")
# Spheres: the glyph's unit sphere has radius 0.5, so scaling by the radius array times 2 gives
# each sphere its own radius.
spheres = Glyph(Input=particles, GlyphType="Sphere")
spheres.ScaleArray = ["POINTS", "radius"]
spheres.ScaleFactor = 2.0
spheres.GlyphMode = "All Points"
display = Show(spheres, view)
ColorBy(display, ("POINTS", "fragment"))
display.RescaleTransferFunctionToDataRange(True, False)

bonds = series("bonds.pvd")
if bonds is not None:
    bond_display = Show(bonds, view)
    ColorBy(bond_display, ("CELLS", "state"))
    bond_display.LineWidth = 2.0
broken = series("broken_bonds.pvd")
if broken is not None:
    broken_display = Show(broken, view)
    broken_display.SetRepresentationType("Points")
    broken_display.PointSize = 4.0
    ColorBy(broken_display, ("POINTS", "break_time_s"))
plates = series("plates.pvd")
if plates is not None:
    plate_display = Show(plates, view)
    plate_display.Opacity = 0.3

scene = GetAnimationScene()
scene.UpdateAnimationUsingDataTimeSteps()
times = list(particles.TimestepValues) if particles.TimestepValues else [0.0]
scene.AnimationTime = args.time if args.time is not None else times[-1]
# A side view, 20° above the plates' plane (the loading axis of a uniaxial test is z).
ResetCamera(view)
GetActiveCamera().Elevation(-70)
view.CameraViewUp = [0.0, 0.0, 1.0]
ResetCamera(view)
Render(view)
if args.screenshot:
    SaveScreenshot(args.screenshot, view, ImageResolution=[1200, 900])
    print(f"paraview_open_run: wrote {args.screenshot} (t = {scene.AnimationTime} s)")
