#!/usr/bin/env python3
"""Writes the scenes of docs/many-reference.md's measurements to stdout.

usage: many_reference_scene.py gas N [--phi F] [--collisions C] [--restitution-a A]
       many_reference_scene.py bed N [--end T]
       many_reference_scene.py dense N [--end T] [--spread S] [--elastic]

gas: N spheres (R = 1 mm, 2500 kg/m^3) at random in a periodic cube at
volume fraction F (default 0.15), velocity components uniform in +-1 m/s,
law hertz (elastic; `--restitution-a A` makes it tsuji with damping a),
end_time long enough for C collisions per body (default 100) by Enskog's
collision rate 4 sqrt(pi) n d^2 g(phi) sqrt(T/m) with T the granular
temperature. bed: N spheres falling under gravity onto a floor in a box
periodic in x and y (tsuji, e = 0.9), until --end (default 0.1 s).
dense: N spheres stacked on a simple cubic lattice (k x k per layer, k the
nearest integer to N^(1/3); spacing 2 R + 1 um: volume fraction 0.52) on a
floor under gravity, box periodic in x and y with one lattice spacing per
column, velocity components uniform in +-S (default 1e-3 m/s), tsuji
e = 0.9, until --end (default 0.02 s): every sphere rests on the one below,
its contacts enduring (kinetic energy of 1e-3 m/s below the elastic energy
its weight stores). --elastic: law hertz (no damping), for the energy
balance."""
import math
import sys


def main():
    a = sys.argv[1:]
    if len(a) < 2 or a[0] not in ("gas", "bed", "dense"):
        print(__doc__)
        return 2
    kind, n = a[0], int(a[1])
    opt = lambda k, d: float(a[a.index(k) + 1]) if k in a else d
    R, rho = 1e-3, 2500.0
    k_pair, k_wall = 819072.5192306921, 1158343.4652631423
    if kind == "gas":
        phi = opt("--phi", 0.15)
        coll = opt("--collisions", 100.0)
        side = (n * 4 / 3 * math.pi * R**3 / phi) ** (1 / 3)
        d = 2 * R
        g = (1 - phi / 2) / (1 - phi) ** 3  # Carnahan-Starling contact value
        vrms1 = 1 / math.sqrt(3)  # one component uniform in +-1
        rate = 4 * math.sqrt(math.pi) * (n / side**3) * d * d * g * vrms1
        end = coll / rate
        damp = opt("--restitution-a", 0.0)
        law = f'law = "tsuji"\nk = {k_pair}\na = {damp}' if damp > 0 else f'law = "hertz"\nk = {k_pair}'
        print(f"""# generated: scripts/many_reference_scene.py {' '.join(a)}
# {n} spheres, volume fraction {phi}, {coll:g} collisions per body (Enskog estimate)
[scene]
name = "gas{n}"
dimension = 3
end_time = {end:.6g}
sample_interval = {end / 10:.6g}
box = {{ min = [0.0, 0.0, 0.0], max = [{side}, {side}, {side}] }}
periodic = [true, true, true]

[[fill]]
prefix = "p"
count = {n}
region = {{ min = [0.0, 0.0, 0.0], max = [{side}, {side}, {side}] }}
arrangement = "random"
radius = {R}
density = {rho}
velocity_spread = 1.0
seed = 7

[[contact]]
rule = "all-body-pairs"
{law}""")
    elif kind == "dense":
        end = opt("--end", 0.02)
        spread = opt("--spread", 1e-3)
        k = max(3, round(n ** (1 / 3)))
        layers = -(-n // (k * k))
        h = 2 * R + 1e-6  # the lattice fill's spacing
        side = k * h
        top = layers * h + 0.002
        if "--elastic" in a:
            pair_law = f'law = "hertz"\nk = {k_pair}'
            wall_law = f'law = "hertz"\nk = {k_wall}'
        else:
            pair_law = f'law = "tsuji"\nk = {k_pair}\na = 0.07494953070065939'
            wall_law = f'law = "tsuji"\nk = {k_wall}\na = 0.07494953070065939'
        print(f"""# generated: scripts/many_reference_scene.py {' '.join(a)}
# {n} spheres on a {k} x {k} x {layers} simple cubic lattice resting on a floor
[scene]
name = "dense{n}"
dimension = 3
end_time = {end}
sample_interval = {end / 10}
gravity = [0.0, 0.0, -9.81]
box = {{ min = [0.0, 0.0, 0.0], max = [{side!r}, {side!r}, {top!r}] }}
periodic = [true, true, false]

[[fill]]
prefix = "g"
count = {n}
region = {{ min = [0.0, 0.0, 0.0], max = [{side!r}, {side!r}, {top!r}] }}
arrangement = "lattice"
radius = {R}
density = {rho}
velocity_spread = {spread}
seed = 1

[[wall]]
id = "floor"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]

[[contact]]
rule = "all-body-pairs"
{pair_law}

[[contact]]
rule = "bodies-with-wall"
wall = "floor"
{wall_law}""")
    else:
        end = opt("--end", 0.1)
        side = 0.012 * (n / 100) ** (1 / 3) if n > 100 else 0.012
        side = max(side, 0.0121)
        height = max(0.02, n * 4 / 3 * math.pi * R**3 / (0.2 * side * side) + 0.004)
        print(f"""# generated: scripts/many_reference_scene.py {' '.join(a)}
# {n} spheres falling onto a floor, box periodic in x and y
[scene]
name = "bed{n}"
dimension = 3
end_time = {end}
sample_interval = {end / 10}
gravity = [0.0, 0.0, -9.81]
box = {{ min = [0.0, 0.0, 0.0], max = [{side}, {side}, {height + 0.002}] }}
periodic = [true, true, false]

[[fill]]
prefix = "g"
count = {n}
region = {{ min = [0.0, 0.0, 0.002], max = [{side}, {side}, {height}] }}
arrangement = "random"
radius = {R}
density = {rho}
seed = 1

[[wall]]
id = "floor"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]

[[contact]]
rule = "all-body-pairs"
law = "tsuji"
k = {k_pair}
a = 0.07494953070065939

[[contact]]
rule = "bodies-with-wall"
wall = "floor"
law = "tsuji"
k = {k_wall}
a = 0.07494953070065939""")
    return 0


if __name__ == "__main__":
    sys.exit(main())
