#!/usr/bin/env python3
"""Throughput of pair_style demlab in LAMMPS on the settled-bed scene, beside
LAMMPS's own `pair_style granular` (hertz, tsuji damping) and demlab's engine
(docs/lammps.md, "Throughput").

The bed: scripts/peers/bed_scene.py (N spheres of radius 1 mm on demlab's
lattice fill, about 10 layers deep, periodic in x and y, on a floor; law
tsuji for restitution 0.9, frictionless; dt = t_c/50). Per N and rank count:

- demlab-lammps on `demlab export lammps` of that scene (pair_style demlab,
  fix wall/demlab, fix nve/demlab), without its dump;
- the same data file with LAMMPS's `pair_style granular` `hertz 4/3 Y* 0.9
  damping tsuji tangential linear_nohistory 0 0`, `fix wall/gran granular`
  the same on the floor, fix nve/sphere (the same model up to LAMMPS's
  damping from e and its integrator: the cost, not the trajectory, is
  compared);
- `demlab run SCENE --method verlet --threads T` (T = the rank count);
- with --table, also the table method: `demlab export lammps --method
  table` (pair_coeff ... table FILE, fix wall/demlab ... table FILE, fix
  table/demlab) from the same settled state, and `demlab run --method
  table` (one thread: the many-body table kernel has no threads).

One demlab-lammps run settles the lattice for --warm steps (not timed; it
ends with write_data); each timed LAMMPS run starts from that state and runs
--steps steps, whose `Loop time` gives particle-steps/s = N steps / loop
time. demlab runs warm + steps from the lattice and its summary.json gives
cost.particle_steps_per_s over the whole span (settling included).
The median of --repeat runs. Writes OUT/lammps_bed.csv and .md (default
out/lammps-bed). Standard library only.

    scripts/peers/lammps_bed.py [--sizes 10000] [--ranks 1,2] [--steps 2000] [--warm 25000]
        [--repeat 3] [--table] [--demlab build/release/demlab] [--lammps build/release/demlab-lammps]
"""

import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import bed_scene as bed  # noqa: E402


def run(cmd, cwd):
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit("lammps_bed: %s failed (%d):\n%s%s" % (" ".join(cmd), p.returncode,
                                                       p.stdout[-2000:], p.stderr[-2000:]))
    return p.stdout


def mpi(np):
    if np == 1:
        return []
    cmd = ["mpirun", "-np", str(np), "--oversubscribe"]
    if os.geteuid() == 0:
        cmd.append("--allow-run-as-root")
    return cmd


def granular_input(demlab_input):
    """The exported input with LAMMPS's own granular model in place of demlab's."""
    kn = 4.0 / 3.0 * bed.y_star()
    e = bed.RESTITUTION
    model = "hertz %r %r damping tsuji tangential linear_nohistory 0 0" % (kn, e)
    out = []
    for line in demlab_input.splitlines():
        if line.startswith("pair_style demlab"):
            out.append("pair_style granular")
        elif line.startswith("pair_coeff"):
            out.append("pair_coeff * * " + model)
        elif " wall/demlab " in line:
            out.append("fix floor all wall/gran granular %s zplane 0.0 NULL" % model)
        elif line.startswith("fix integrate"):
            out.append("fix integrate all nve/sphere")
        else:
            out.append(line)
    return "\n".join(out) + "\n"


def settle_input(text, warm):
    lines = [l for l in text.splitlines() if not l.startswith(("dump", "run "))]
    return "\n".join(lines + ["thermo %d" % warm, "run %d" % warm, "write_data settled.data"]) + "\n"


def timed_input(text, steps):
    lines = [l for l in text.splitlines() if not l.startswith(("dump", "run "))]
    lines = [l.replace("read_data data.lammps", "read_data settled.data") for l in lines]
    return "\n".join(lines + ["thermo %d" % steps, "run %d" % steps]) + "\n"


def loop_time(log):
    times = re.findall(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps", log)
    return float(times[-1][0])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", default="10000")
    ap.add_argument("--ranks", default="1,2")
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--warm", type=int, default=25000)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--table", action="store_true", help="also the table method")
    ap.add_argument("--demlab", default=os.path.join(ROOT, "build", "release", "demlab"))
    ap.add_argument("--lammps", default=os.path.join(ROOT, "build", "release", "demlab-lammps"))
    ap.add_argument("-o", "--output", default=os.path.join(ROOT, "out", "lammps-bed"))
    a = ap.parse_args()
    a.demlab, a.lammps = os.path.abspath(a.demlab), os.path.abspath(a.lammps)
    a.output = os.path.abspath(a.output)  # the codes run inside its folders
    os.makedirs(a.output, exist_ok=True)
    dt = bed.time_step()
    rows = []
    for n in [int(x) for x in a.sizes.split(",")]:
        d = os.path.join(a.output, "n%d" % n)
        shutil.rmtree(d, ignore_errors=True)
        os.makedirs(d)
        lay = bed.layout(n, 10, 1, 0.1)
        scene = os.path.join(d, "bed.toml")
        with open(scene, "w") as f:
            f.write(bed.demlab_scene(lay, dt, a.warm + a.steps))
        lmp = os.path.join(d, "lammps")
        run([a.demlab, "export", "lammps", scene, "--dt", repr(dt), "-o", lmp], d)
        with open(os.path.join(lmp, "in.lammps")) as f:
            exported = f.read()
        with open(os.path.join(lmp, "in.settle"), "w") as f:
            f.write(settle_input(exported, a.warm))
        run([a.lammps, "-in", "in.settle", "-log", "none"], lmp)
        inputs = {"pair_style demlab": timed_input(exported, a.steps),
                  "pair_style granular": timed_input(granular_input(exported), a.steps)}
        if a.table:
            tdir = os.path.join(d, "lammps-table")
            run([a.demlab, "export", "lammps", scene, "--dt", repr(dt), "-o", tdir, "--method",
                 "table", "--table-cache", os.path.join(d, "tables")], d)
            with open(os.path.join(tdir, "in.lammps")) as f:
                inputs["pair_style demlab-table"] = timed_input(f.read(), a.steps)
        for name, text in inputs.items():
            path = os.path.join(lmp, "in." + name.split()[1])  # in.demlab-table: the tables
            with open(path, "w") as f:
                f.write(text)
        for np in [int(x) for x in a.ranks.split(",")]:
            for name in inputs:
                rates = []
                for _ in range(a.repeat):
                    log = run(mpi(np) + [a.lammps, "-in", "in." + name.split()[1], "-log",
                                         "none"], lmp)
                    rates.append(n * a.steps / loop_time(log))
                rows.append((n, np, "LAMMPS " + name, statistics.median(rates)))
                print(rows[-1], flush=True)
            rates = []
            for _ in range(a.repeat):
                out = os.path.join(d, "demlab-t%d" % np)
                run([a.demlab, "run", scene, "--method", "verlet", "--dt", repr(dt), "--threads",
                     str(np), "--trajectory", "none", "-o", out], d)
                with open(os.path.join(out, "summary.json")) as f:
                    rates.append(json.load(f)["cost"]["particle_steps_per_s"])
            rows.append((n, np, "demlab run --method verlet (threads)", statistics.median(rates)))
            print(rows[-1], flush=True)
            if a.table and np == 1:
                rates = []
                for _ in range(a.repeat):
                    out = os.path.join(d, "demlab-table")
                    run([a.demlab, "run", scene, "--method", "table", "--dt", repr(dt),
                         "--table-cache", os.path.join(d, "tables"), "--trajectory", "none",
                         "-o", out], d)
                    with open(os.path.join(out, "summary.json")) as f:
                        rates.append(json.load(f)["cost"]["particle_steps_per_s"])
                rows.append((n, np, "demlab run --method table", statistics.median(rates)))
                print(rows[-1], flush=True)
    with open(os.path.join(a.output, "lammps_bed.csv"), "w") as f:
        f.write("n,ranks,code,particle_steps_per_s\n")
        for r in rows:
            f.write("%d,%d,%s,%.6g\n" % r)
    with open(os.path.join(a.output, "lammps_bed.md"), "w") as f:
        f.write("| spheres | ranks (threads) | code | particle-steps/s |\n|---|---|---|---|\n")
        for r in rows:
            f.write("| %d | %d | %s | %.3g |\n" % r)
    print(open(os.path.join(a.output, "lammps_bed.md")).read())


if __name__ == "__main__":
    main()
