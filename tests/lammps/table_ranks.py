#!/usr/bin/env python3
"""The per-contact state of the table method in LAMMPS (docs/lammps.md,
"Table contacts"): a dense periodic gas of 125 spheres with kuwabara-kono,
whose table steps read each contact's impact speed (kept by fix
table/demlab's contact lists), run by demlab-lammps on 1 rank and on 2 ranks
with newton on and off. The 2-rank runs must agree with the 1-rank run
within --tol m over the first 500 steps (every 50): a contact whose state
were lost on its way to another rank or to a ghost's owner takes the elastic
estimate of its impact speed instead, which moved the spheres by 1e-7 m
within 250 steps (measured; docs/lammps.md); without the reverse
communication of the lists the newton off run (which does not need it)
differs from the others by 1.4e-7 m. The runs that keep the state differ
by the rounding of other summation orders, amplified where a state crosses
between the table's grid and its curve (4.8e-13 m). The rank test does not
see a state lost everywhere alike: the kuwabara-kono agreement with `demlab
run` (collide_kk.toml) does.

    table_ranks.py --demlab DEMLAB --lammps DEMLAB_LAMMPS --work DIR [--mpirun MPIRUN]
"""
import argparse
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from agreement import mpi_prefix  # noqa: E402

MASS = 2500.0 * (4.0 * math.pi / 3.0 * 0.001 ** 3)
M_EFF = 1.0 / (1.0 / MASS + 1.0 / MASS)
L = 0.012

INPUT = """units si
{newton}atom_style sphere
boundary p p p
region box block 0 {L} 0 {L} 0 {L}
create_box 1 box
lattice sc 0.0024
create_atoms 1 box
set type 1 diameter 0.002 density 2500
velocity all create 7e17 4321 loop geom
comm_modify vel yes
pair_style demlab
pair_coeff * * kuwabara-kono k 819072.5 c 2 table {table}
neighbor 0.0001 bin
neigh_modify delay 0 every 1 check yes
fix integrate all table/demlab
timestep 2e-6
dump samples all custom 50 dump.{tag} id x y z vx vy vz
dump_modify samples sort id format float %.17g
run 500
"""


def frames(path):
    out = []
    for block in open(path).read().split("ITEM: TIMESTEP\n")[1:]:
        lines = block.split("\n")
        head = lines.index("ITEM: ATOMS id x y z vx vy vz")
        out.append({int(w[0]): [float(x) for x in w[1:4]]
                    for w in (line.split() for line in lines[head + 1:] if line.strip())})
    return out


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--demlab", required=True)
    p.add_argument("--lammps", required=True)
    p.add_argument("--mpirun", default="mpirun")
    p.add_argument("--work", required=True)
    p.add_argument("--tol", type=float, default=1e-11)
    a = p.parse_args()
    os.makedirs(a.work, exist_ok=True)
    table = os.path.join(os.path.abspath(a.work), "kk.dlt")
    if not os.path.exists(table):
        cmd = [a.demlab, "table", "build", "--law", "kuwabara-kono", "--k", "819072.5", "--c",
               "2", "--mass", repr(M_EFF), "--dt", "2e-6", "--vmax", "5", "--accuracy", "1e-4",
               "-o", table]
        if subprocess.run(cmd, capture_output=True).returncode != 0:
            print(" ".join(cmd), "failed")
            return 1
    runs = {"1": (1, ""), "2 ranks, newton on": (2, ""), "2 ranks, newton off": (2, "newton off\n")}
    dumps = {}
    for tag, (np, newton) in runs.items():
        name = tag.replace(" ", "").replace(",", "-")
        path = os.path.join(a.work, "in." + name)
        with open(path, "w") as f:
            f.write(INPUT.format(newton=newton, L=L, table=table, tag=name))
        cmd = mpi_prefix(a.mpirun, np) + [os.path.abspath(a.lammps), "-in", path, "-log", "none",
                                          "-screen", "none"]
        r = subprocess.run(cmd, cwd=a.work, capture_output=True, text=True)
        if r.returncode != 0:
            print(" ".join(cmd), "->", r.returncode, r.stdout[-2000:], r.stderr[-2000:])
            return 1
        dumps[tag] = frames(os.path.join(a.work, "dump." + name))
    one = dumps["1"]
    moved = max(min(abs(one[-1][k][c] - one[0][k][c]), L - abs(one[-1][k][c] - one[0][k][c]))
                for k in one[0] for c in range(3))
    status = 0
    for tag in ("2 ranks, newton on", "2 ranks, newton off"):
        worst = 0.0
        for fa, fb in zip(one, dumps[tag]):
            for k, xa in fa.items():
                for c in range(3):
                    d = abs(xa[c] - fb[k][c])
                    worst = max(worst, min(d, abs(d - L)))
        ok = len(dumps[tag]) == len(one) == 11 and worst <= a.tol
        print(f"{tag}: max |dx| against 1 rank {worst:.3g} m over {len(one)} frames "
              f"(tolerance {a.tol:g}; the spheres moved up to {moved:.3g} m)")
        status |= 0 if ok else 1
    return status


if __name__ == "__main__":
    sys.exit(main())
