#!/usr/bin/env python3
"""Reads demlab's VTK output back with the real VTK reader (python3-vtk9).

usage: read_back.py WRITER DIR
Runs WRITER DIR (tests/vtk/vtk_write_sample.cpp), then checks particles.pvd
(its timesteps and files) and every .vtp through vtkXMLPolyDataReader: point
count, one vertex per point, positions, id, radius, velocity and
angular_velocity exactly against WRITER's expected.txt.
Exit 77 (ctest: skipped) only when the vtk module is not installed.
"""
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

try:
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
except ImportError:
    print("python3-vtk9 is not installed: skipped (scripts/setup installs it)")
    sys.exit(77)


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


writer, out = sys.argv[1], sys.argv[2]
shutil.rmtree(out, ignore_errors=True)
os.makedirs(out)
subprocess.run([writer, out], check=True)

frames = []
with open(os.path.join(out, "expected.txt")) as f:
    for line in f:
        w = line.split()
        if w[0] == "frame":
            frames.append((float.fromhex(w[1]), int(w[2]), w[3] == "1", []))
        else:
            frames[-1][3].append([float.fromhex(t) for t in w])

pvd = ET.parse(os.path.join(out, "particles.pvd")).getroot()
if pvd.get("type") != "Collection":
    fail("particles.pvd is not a VTK Collection")
sets = pvd.find("Collection").findall("DataSet")
if len(sets) != len(frames):
    fail(f"particles.pvd lists {len(sets)} files, {len(frames)} were written")

for (t, n, spin, rows), ds in zip(frames, sets):
    if float(ds.get("timestep")) != t:
        fail(f"timestep {ds.get('timestep')} != {t!r}")
    path = os.path.join(out, ds.get("file"))
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    if reader.GetErrorCode() != 0:
        fail(f"{path}: reader error {reader.GetErrorCode()}")
    poly = reader.GetOutput()
    if poly.GetNumberOfPoints() != n:
        fail(f"{path}: {poly.GetNumberOfPoints()} points, expected {n}")
    if poly.GetNumberOfVerts() != n:
        fail(f"{path}: {poly.GetNumberOfVerts()} vertices, expected {n}")
    pd = poly.GetPointData()
    ident, radius, vel = pd.GetArray("id"), pd.GetArray("radius"), pd.GetArray("velocity")
    spin_arr = pd.GetArray("angular_velocity")
    if ident is None or radius is None or vel is None:
        fail(f"{path}: id, radius or velocity missing")
    if (spin_arr is not None) != spin:
        fail(f"{path}: angular_velocity present = {spin_arr is not None}, expected {spin}")
    verts = poly.GetVerts()
    for i, row in enumerate(rows):
        if list(poly.GetPoint(i)) != row[0:3]:
            fail(f"{path}: point {i} = {poly.GetPoint(i)}, expected {row[0:3]}")
        if ident.GetValue(i) != i:
            fail(f"{path}: id {i} = {ident.GetValue(i)}")
        if radius.GetValue(i) != row[3]:
            fail(f"{path}: radius {i} = {radius.GetValue(i)!r}, expected {row[3]!r}")
        if list(vel.GetTuple3(i)) != row[4:7]:
            fail(f"{path}: velocity {i} = {vel.GetTuple3(i)}, expected {row[4:7]}")
        if spin and list(spin_arr.GetTuple3(i)) != row[7:10]:
            fail(f"{path}: angular_velocity {i} = {spin_arr.GetTuple3(i)}, expected {row[7:10]}")
    conn = verts.GetConnectivityArray()
    if [int(conn.GetValue(i)) for i in range(conn.GetNumberOfValues())] != list(range(n)):
        fail(f"{path}: vertex i is not point i")
print(f"ok: {len(frames)} frames read back by VTK exactly")
