#!/usr/bin/env python3
"""Renders one frame of a demlab run's VTK output as a PNG picture, without
ParaView: the .vtp is read with VTK's own reader (python3-vtk9) and drawn
by gnuplot (pngcairo) as circles of the bodies' radii, coloured by speed.

view "side": every body projected on the (x, z) plane, the nearer ones
(smaller y) drawn last. view "slab": only the bodies whose centre lies
within one largest diameter of the box's middle in y, projected on (x, z).

    scripts/render_particles.py RUN_DIR [--frame N|last] [--view side|slab]
        [--title T] -o OUT.png
"""
import argparse
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

try:
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
except ImportError:
    sys.exit("render_particles: python3-vtk9 is missing (apt-get install python3-vtk9)")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("--frame", default="last")
    ap.add_argument("--view", choices=["side", "slab"], default="side")
    ap.add_argument("--title", default="")
    ap.add_argument("-o", "--output", required=True)
    a = ap.parse_args()
    sets = ET.parse(os.path.join(a.run, "particles.pvd")).getroot().findall("./Collection/DataSet")
    if not sets:
        sys.exit(f"render_particles: {a.run}/particles.pvd names no frame")
    ds = sets[-1] if a.frame == "last" else sets[int(a.frame)]
    r = vtkXMLPolyDataReader()
    r.SetFileName(os.path.join(a.run, ds.get("file")))
    r.Update()
    poly = r.GetOutput()
    pd = poly.GetPointData()
    rad, vel = pd.GetArray("radius"), pd.GetArray("velocity")
    n = poly.GetNumberOfPoints()
    bodies = []
    for i in range(n):
        x, y, z = poly.GetPoint(i)
        vx, vy, vz = vel.GetTuple3(i)
        bodies.append((y, x, z, rad.GetValue(i), (vx * vx + vy * vy + vz * vz) ** 0.5))
    if a.view == "slab":
        ys = [b[0] for b in bodies]
        mid, width = 0.5 * (min(ys) + max(ys)), 2 * max(b[3] for b in bodies)
        bodies = [b for b in bodies if abs(b[0] - mid) <= width]
    bodies.sort(key=lambda b: -b[0])  # far first, near last
    with tempfile.TemporaryDirectory() as tmp:
        data = os.path.join(tmp, "bodies.dat")
        with open(data, "w") as f:
            for _, x, z, rr, s in bodies:
                f.write(f"{x!r} {z!r} {rr!r} {s!r}\n")
        title = a.title or f"{os.path.basename(os.path.normpath(a.run))}, t = {float(ds.get('timestep')):.3g} s"
        gp = "\n".join([
            "set terminal pngcairo size 900,900 enhanced font 'Sans,11'",
            f"set output '{a.output}'",
            f"set title '{title} ({len(bodies)} of {n} bodies, {a.view} view)' noenhanced",
            "set size ratio -1", "set xlabel 'x (m)'", "set ylabel 'z (m)'",
            "set cblabel 'speed (m/s)'", "set palette rgb 33,13,10",
            "set style fill solid 0.9 border lc rgb '#303030'",
            f"plot '{data}' using 1:2:3:4 with circles lc palette notitle",
        ])
        res = subprocess.run(["gnuplot"], input=gp, text=True, capture_output=True)
        if res.returncode != 0:
            sys.exit("render_particles: gnuplot failed: " + res.stderr)
    print(f"{a.output}: {len(bodies)} bodies drawn from {ds.get('file')}")


if __name__ == "__main__":
    main()
