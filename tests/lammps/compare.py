#!/usr/bin/env python3
"""The largest difference between a demlab trajectory.csv and a LAMMPS dump
of the same exported scene (docs/lammps.md): positions (on periodic axes
the nearest image, with --box L,L,L) and velocities, over every sample the
two share. Prints `max_dx MAX_DX max_dv MAX_DV samples N`; exits 1 when
--tol-x / --tol-v are given and exceeded, or when the samples differ."""
import argparse
import csv
import sys


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    head = rows[0]
    ids = [h[:-2] for h in head[1:] if h.endswith(".x")]
    col = {h: i for i, h in enumerate(head)}
    out = {}
    for r in rows[1:]:
        t = float(r[0])
        out[round(t, 12)] = [
            [float(r[col[f"{b}.{c}"]]) for c in ("x", "y", "z", "vx", "vy", "vz")] for b in ids
        ]
    return out


def read_dump(path, dt):
    out = {}
    with open(path) as f:
        lines = f.read().split("\n")
    i = 0
    while i < len(lines):
        if not lines[i].startswith("ITEM: TIMESTEP"):
            i += 1
            continue
        step = int(lines[i + 1])
        n = int(lines[i + 3])
        cols = lines[i + 8].split()[2:]
        c = {h: k for k, h in enumerate(cols)}
        atoms = [None] * n
        for line in lines[i + 9 : i + 9 + n]:
            w = line.split()
            atoms[int(w[c["id"]]) - 1] = [float(w[c[k]]) for k in ("x", "y", "z", "vx", "vy", "vz")]
        out[round(step * dt, 12)] = atoms
        i += 9 + n
    return out


def main():
    p = argparse.ArgumentParser()
    p.add_argument("csv")
    p.add_argument("dump")
    p.add_argument("--dt", type=float, required=True)
    p.add_argument("--box", default="")
    p.add_argument("--tol-x", type=float)
    p.add_argument("--tol-v", type=float)
    a = p.parse_args()
    box = [float(x) for x in a.box.split(",")] if a.box else None
    d, l = read_csv(a.csv), read_dump(a.dump, a.dt)
    if sorted(d) != sorted(l):
        print(f"samples differ: demlab {len(d)} at {sorted(d)[:3]}..., lammps {len(l)} at {sorted(l)[:3]}...")
        return 1
    mx = mv = 0.0
    for t in d:
        for bd, bl in zip(d[t], l[t]):
            for k in range(3):
                dx = bd[k] - bl[k]
                if box:
                    dx -= round(dx / box[k]) * box[k]
                mx = max(mx, abs(dx))
                mv = max(mv, abs(bd[k + 3] - bl[k + 3]))
    print(f"max_dx {mx:.3e} max_dv {mv:.3e} samples {len(d)}")
    if (a.tol_x is not None and not mx <= a.tol_x) or (a.tol_v is not None and not mv <= a.tol_v):
        print(f"exceeds the tolerance (x {a.tol_x}, v {a.tol_v})")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
