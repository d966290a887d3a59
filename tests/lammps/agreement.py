#!/usr/bin/env python3
"""One agreement case of pair_style demlab (docs/lammps.md): export SCENE,
run it with demlab-lammps on NP ranks and with `demlab run --method verlet`
(or, with --method table, the table method: pair_coeff ... table FILE and
fix table/demlab against `demlab run --method table`, both reading the
tables of --table-cache) at the same step, and compare the trajectories (compare.py) within the
given tolerances. With --reference, also read the dump back (`demlab import
lammps`) and check that it scores against demlab's reference as demlab's
own run does (the same max_position to 1e-9 relative)."""
import argparse
import json
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import compare  # noqa: E402


def run(cmd, cwd=None):
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if p.returncode != 0:
        print(" ".join(cmd), "->", p.returncode, "\n", p.stdout[-3000:], p.stderr[-3000:])
        sys.exit(1)
    return p.stdout


def mpi_prefix(mpirun, np):
    if np == 1:
        return []
    cmd = [mpirun, "-np", str(np), "--oversubscribe"]
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        cmd.append("--allow-run-as-root")
    return cmd


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--demlab", required=True)
    p.add_argument("--lammps", required=True)
    p.add_argument("--mpirun", default="mpirun")
    p.add_argument("--scene", required=True)
    p.add_argument("--dt", required=True)
    p.add_argument("--np", type=int, default=1)
    p.add_argument("--work", required=True)
    p.add_argument("--tol-x", type=float, required=True)
    p.add_argument("--tol-v", type=float, required=True)
    p.add_argument("--box", default="")
    p.add_argument("--reference", action="store_true")
    p.add_argument("--method", default="verlet", choices=["verlet", "table"])
    p.add_argument("--table-cache", default="",
                   help="--method table: the table cache both runs read (built if missing)")
    p.add_argument("--newton-off", action="store_true",
                   help="run LAMMPS with newton off (pairs with ghosts computed on both ranks)")
    p.add_argument("--nve-sphere-identical", action="store_true",
                   help="also run with fix nve/sphere: the dump must be the same bytes")
    a = p.parse_args()
    a.demlab, a.lammps, a.scene = (os.path.abspath(x) for x in (a.demlab, a.lammps, a.scene))
    shutil.rmtree(a.work, ignore_errors=True)
    lmp = os.path.join(a.work, "lammps")
    cache = ["--table-cache", os.path.abspath(a.table_cache)] if a.table_cache else []
    method = ["--method", a.method] + (cache if a.method == "table" else [])
    run([a.demlab, "export", "lammps", a.scene, "--dt", a.dt, "-o", lmp] + method)
    if a.newton_off:
        path = os.path.join(lmp, "in.lammps")
        text = open(path).read()
        if "units si\n" not in text:
            print("--newton-off: no 'units si' line in", path)
            return 1
        open(path, "w").write(text.replace("units si\n", "units si\nnewton off\n", 1))
    run(mpi_prefix(a.mpirun, a.np) + [a.lammps, "-in", "in.lammps", "-log", "log.lammps",
                                      "-screen", "none"], cwd=lmp)
    dump = os.path.join(lmp, "dump.lammpstrj")
    calibrated = [float(line.split(" a ")[1].split()[0])
                  for line in open(os.path.join(lmp, "log.lammps"))
                  if "calibrated by the reference solver" in line]
    mine = os.path.join(a.work, "demlab")
    cmd = [a.demlab, "run", a.scene, "--dt", a.dt, "-o", mine, "--trajectory", "csv"] + method
    ref = os.path.join(a.work, "reference")
    if a.reference:
        run([a.demlab, "reference", a.scene, "-o", ref])
        cmd += ["--reference", ref]
    run(cmd)
    args = [os.path.join(mine, "trajectory.csv"), dump, "--dt", a.dt, "--tol-x", str(a.tol_x),
            "--tol-v", str(a.tol_v)]
    if a.box:
        args += ["--box", a.box]
    # A rule's restitution: pair_style demlab must calibrate the value demlab did.
    cal = [c["value"] for c in json.load(open(os.path.join(mine, "summary.json"))).get(
        "calibration", []) if "rule" in c]
    # (a wall rule's calibration is not logged: compare the values as sets;
    # --method table's export writes the calibrated a itself, which the
    # pair checks against its table's)
    if a.method == "table":
        cal = []
    if cal and set(calibrated) != set(cal):
        print(f"calibrated damping: pair_style demlab {calibrated}, demlab run {cal}")
        return 1
    if cal:
        print(f"calibrated damping a = {cal[0]!r} in both")
    if a.nve_sphere_identical:
        sph = os.path.join(a.work, "nve-sphere")
        shutil.copytree(lmp, sph)
        with open(os.path.join(sph, "in.lammps")) as f:
            text = f.read().replace("fix integrate all nve/demlab", "fix integrate all nve/sphere")
        with open(os.path.join(sph, "in.lammps"), "w") as f:
            f.write(text)
        run(mpi_prefix(a.mpirun, a.np) + [a.lammps, "-in", "in.lammps", "-log", "none",
                                          "-screen", "none"], cwd=sph)
        if open(dump, "rb").read() != open(os.path.join(sph, "dump.lammpstrj"), "rb").read():
            print("fix nve/sphere's dump differs from fix nve/demlab's")
            return 1
        print("fix nve/sphere's dump is fix nve/demlab's, byte for byte")
    sys.argv = ["compare.py"] + args
    status = compare.main()
    if status != 0 or not a.reference:
        return status
    imp = os.path.join(a.work, "import")
    run([a.demlab, "import", "lammps", dump, "--scene", a.scene, "--dt", a.dt, "--reference",
         ref, "-o", imp])
    e_run = json.load(open(os.path.join(mine, "summary.json")))["error"]["max_position"]
    e_imp = json.load(open(os.path.join(imp, "summary.json")))["error"]["max_position"]
    print(f"max_position against the reference: demlab run {e_run:.12e}, "
          f"LAMMPS dump {e_imp:.12e}")
    if not (e_run > 0 and abs(e_imp - e_run) <= 1e-9 * e_run):
        print("the LAMMPS dump does not score as demlab's run")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
