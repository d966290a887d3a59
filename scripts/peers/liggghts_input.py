"""The peer_hertz_bounce scene in LIGGGHTS' terms: input scripts, dump reader.

The material of the LIGGGHTS run (Young's modulus, Poisson's ratio) is fixed
here; read_scene() checks that LIGGGHTS' Hertz stiffness 4/3 Y* sqrt(R)
(normal_model_hertz.h: k_n = 4/3 Y* sqrt(R* delta), F_n = k_n delta) equals
the scene's k, so the two codes cannot drift apart silently.
"""

import math
import re
import sys
import tomllib

YOUNG = 5e7  # Pa, one atom type shared by the sphere and the primitive wall
POISSON = 0.3


def read_scene(path):
    with open(path, "rb") as f:
        d = tomllib.load(f)
    (b,) = d["body"]
    (w,) = d["wall"]
    (c,) = d["contact"]
    if c["law"] != "hertz" or w["normal"] != [0.0, 0.0, 1.0] or w["point"][2] != 0.0:
        sys.exit("run_peers: %s: expected a hertz contact with the wall z = 0" % path)
    g = -d["scene"]["gravity"][2]
    R = b["radius"]
    y_star = YOUNG / (2 * (1 - POISSON**2))
    k = 4.0 / 3.0 * y_star * math.sqrt(R)
    if abs(k / c["k"] - 1) > 1e-12:
        sys.exit("run_peers: %s: k = %r but LIGGGHTS' 4/3 Y* sqrt(R) = %r" % (path, c["k"], k))
    return {"body": b["id"], "R": R, "density": b["density"], "z0": b["position"][2],
            "vz0": b["velocity"][2], "g": g, "k": c["k"],
            "end_time": d["scene"]["end_time"]}


def grid(sc, n):
    """n sphere centres (x, y) on a square grid, 3 radii apart: no sphere touches another."""
    side = math.ceil(math.sqrt(n))
    h = 3 * sc["R"]
    return [((i % side) * h, (i // side) * h) for i in range(n)]


def beta(e):
    """LIGGGHTS' beta_eff of a coefficient of restitution (global_properties)."""
    return math.log(e) / math.sqrt(math.log(e) ** 2 + math.pi**2)


def tsuji_a(e):
    """demlab's tsuji `a` for LIGGGHTS' damping at restitution e.

    gamma_n = -2 sqrt(5/6) beta sqrt(S_n m), S_n = 2 Y* sqrt(R delta) = 3/2 k delta^0.5,
    so the dashpot is -2 sqrt(5/6) sqrt(3/2) beta sqrt(m k) delta^0.25 v
    = -sqrt(5) beta sqrt(m k) delta^0.25 v: tsuji with a = -sqrt(5) beta.
    """
    return -math.sqrt(5.0) * beta(e)


def script(sc, dt, nsteps, dump, spheres=((0.0, 0.0),), e=1.0, skin=None,
           neigh_modify="delay 0"):
    R = sc["R"]
    xs = [p[0] for p in spheres]
    ys = [p[1] for p in spheres]
    lo, hi = min(xs + ys) - 4 * R, max(xs + ys) + 4 * R
    # Free flight after the bounce rises v^2 / (2 g) above the wall.
    top = sc["z0"] + R + 1.5 * (sc["vz0"] ** 2 + 2 * sc["g"] * sc["z0"]) / (2 * sc["g"])
    L = [
        "# written by scripts/peers/run_peers.py (see docs/peers.md)",
        "atom_style granular",
        "atom_modify map array",
        "boundary f f f",
        "newton off",
        "communicate single vel yes",
        "units si",
        "region domain block %r %r %r %r %r %r units box" % (lo, hi, lo, hi, -2 * R, top),
        "create_box 1 domain",
        "neighbor %r bin" % (0.1 * R if skin is None else skin),
        "neigh_modify " + neigh_modify,
        "fix m1 all property/global youngsModulus peratomtype %r" % YOUNG,
        "fix m2 all property/global poissonsRatio peratomtype %r" % POISSON,
        "# e = 1: beta = ln e / sqrt(ln^2 e + pi^2) = 0, so gamma_n = 0 (no damping)",
        "fix m3 all property/global coefficientRestitution peratomtypepair 1 %r" % e,
        "fix m4 all property/global coefficientFriction peratomtypepair 1 0.0",
        "pair_style gran model hertz tangential no_history",
        "pair_coeff * *",
        "timestep %r" % dt,
        "fix gravi all gravity %r vector 0.0 0.0 -1.0" % sc["g"],
        "fix wall all wall/gran model hertz tangential no_history primitive type 1 zplane 0.0",
    ]
    for x, y in spheres:
        L.append("create_atoms 1 single %r %r %r units box" % (x, y, sc["z0"]))
    L += [
        "set group all diameter %r density %r" % (2 * R, sc["density"]),
        "velocity all set 0.0 0.0 %r units box" % sc["vz0"],
        "fix integr all nve/sphere",
    ]
    if dump:
        L += ["dump d all custom 1 traj.dump id x y z vx vy vz",
              'dump_modify d format "%d %.17g %.17g %.17g %.17g %.17g %.17g"']
    L.append("run %d" % nsteps)
    return "\n".join(L) + "\n"


def read_dump(path):
    """(z, vz) of atom 1 at every dumped step, in step order."""
    out = []
    with open(path) as f:
        lines = f.read().split("\n")
    i = 0
    while i < len(lines):
        if lines[i].startswith("ITEM: ATOMS"):
            v = lines[i + 1].split()
            out.append((float(v[3]), float(v[6])))
            i += 2
        else:
            i += 1
    return out


def loop_time(log):
    m = re.search(r"Loop time of ([0-9.eE+-]+) on", log)
    if not m:
        sys.exit("run_peers: no 'Loop time' in the LIGGGHTS output")
    return float(m.group(1))


def demlab_scene(sc, spheres, end_time, e=1.0):
    L = ["# written by scripts/peers/run_peers.py: peer_hertz_bounce, %d spheres" % len(spheres),
         "[scene]", 'name = "peer_hertz_bounce_n%d"' % len(spheres), "dimension = 3",
         "end_time = %r" % end_time, "sample_interval = %r" % end_time,
         "gravity = [0.0, 0.0, %r]" % -sc["g"], ""]
    for i, (x, y) in enumerate(spheres):
        bid = sc["body"] if len(spheres) == 1 else "%s%d" % (sc["body"], i)
        L += ["[[body]]", 'id = "%s"' % bid, "density = %r" % sc["density"],
              "radius = %r" % sc["R"], "position = [%r, %r, %r]" % (x, y, sc["z0"]),
              "velocity = [0.0, 0.0, %r]" % sc["vz0"], ""]
    L += ["[[wall]]", 'id = "w"', "point = [0.0, 0.0, 0.0]", "normal = [0.0, 0.0, 1.0]", "",
          "[[contact]]", 'rule = "bodies-with-wall"', 'wall = "w"',
          'law = "hertz"' if e == 1.0 else 'law = "tsuji"', "k = %r" % sc["k"]]
    if e != 1.0:
        L.append("a = %r" % tsuji_a(e))
    return "\n".join(L) + "\n"
