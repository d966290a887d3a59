#!/usr/bin/env python3
"""Two spheres (r = 1 mm, 2500 kg/m^3) meet head-on at 1 m/s in LAMMPS with
`pair_coeff * * tsuji k K restitution 0.8` (pair_style demlab, fix
nve/demlab) at dt = 1e-8 s (t_c/10^4); the rebound speed over the impact
speed must be 0.8 to 1e-5 (measured 0.80000205; docs/lammps.md). With
--granular it prints what LAMMPS's own `pair_style granular ... damping tsuji
0.8` gives instead (0.8534) and checks nothing.

    restitution.py DEMLAB_LAMMPS WORKDIR [--granular]"""
import os
import subprocess
import sys

K = 819072.5192306921  # N/m^1.5: 4/3 E* sqrt(R*), settled_bed's spheres
KN = 36630036.63003662  # pair_style granular's hertz k_n = 4/3 E* (F = k_n sqrt(R* x) x)


def script(granular):
    model = (["pair_style granular",
              "pair_coeff * * hertz %r 0.8 damping tsuji tangential linear_nohistory 0 0" % KN,
              "fix 1 all nve/sphere"] if granular else
             ["pair_style demlab", "pair_coeff * * tsuji k %r restitution 0.8" % K,
              "fix 1 all nve/demlab"])
    return "\n".join([
        "units si", "atom_style sphere", "atom_modify map array", "boundary f f f",
        "region box block -0.01 0.01 -0.01 0.01 -0.01 0.01", "create_box 1 box",
        "create_atoms 1 single -0.00105 0 0", "create_atoms 1 single 0.00105 0 0",
        "set atom 1 diameter 0.002 density 2500 vx 0.5",
        "set atom 2 diameter 0.002 density 2500 vx -0.5", "comm_modify vel yes"] + model + [
        "neighbor 0.0002 bin", "neigh_modify delay 0 every 1 check yes", "timestep 1e-8",
        "variable e equal (vx[2]-vx[1])/1.0", "thermo_style custom step v_e", "thermo 40000",
        "run 40000", ""])


def main():
    exe, work = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    granular = "--granular" in sys.argv[3:]
    os.makedirs(work, exist_ok=True)
    with open(os.path.join(work, "in.restitution"), "w") as f:
        f.write(script(granular))
    p = subprocess.run([exe, "-in", "in.restitution", "-log", "none"], cwd=work,
                       capture_output=True, text=True)
    if p.returncode != 0:
        print(p.stdout[-2000:], p.stderr[-2000:])
        return 1
    lines = p.stdout.splitlines()
    head = next(i for i, l in enumerate(lines) if l.split()[:2] == ["Step", "v_e"])
    e = float(lines[head + 2].split()[1])
    print("restitution %.8f (asked 0.8)%s" % (e, " with pair_style granular" if granular else ""))
    return 0 if granular or abs(e - 0.8) < 1e-5 else 1


if __name__ == "__main__":
    sys.exit(main())
