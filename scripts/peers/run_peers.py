#!/usr/bin/env python3
"""Side-by-side run of demlab and LIGGGHTS on data/scenes/peer_hertz_bounce.toml.

One sphere falls onto a plane wall and bounces off it (undamped Hertz; the
parameter mapping is in the scene's header and docs/peers.md). For dt =
t_c/20, t_c/50, t_c/200 (t_c from `demlab reference`) it runs LIGGGHTS
(fix nve/sphere + fix wall/gran model hertz) and `demlab run --method
verlet`, both writing every step, and scores both against the reference:
rebound speed, step-maximum overlap, position and velocity at the last step,
and the largest difference between the two codes. It repeats that for a
damped case (LIGGGHTS coefficientRestitution 0.9 = demlab tsuji with
a = -sqrt(5) beta) and compares each code with two 1-D Verlet loops that
differ only in the velocity the dashpot sees (verlet_variants.py): that is
the explanation of the difference. Then it times both on 1 sphere and on N
spheres (no per-step output).

Writes OUT/peers.csv, OUT/timing.csv and OUT/peers.md (default OUT:
out/peers). Standard library only. Exit 2 when LIGGGHTS or demlab is
missing or a flag is bad.

    scripts/peers/run_peers.py [--demlab PATH] [--liggghts PATH] [-o OUT]
        [--ratios 20,50,200] [--timing-steps 100000] [--timing-n 1000] [--repeat 3]
        [--damped 0.9]
"""

import argparse
import csv
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import time

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
import liggghts_input as lg  # noqa: E402
import verlet_variants as vv  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SCENE = os.path.join(ROOT, "data", "scenes", "peer_hertz_bounce.toml")


def die(msg):
    print("run_peers: " + msg, file=sys.stderr)
    sys.exit(2)


def run(cmd, cwd=None):
    t0 = time.perf_counter()
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        print(p.stdout + p.stderr, file=sys.stderr)
        sys.exit("run_peers: command failed (%d): %s" % (p.returncode, " ".join(cmd)))
    return p.stdout, wall


def read_demlab_traj(path, body):
    rows = []
    with open(path) as f:
        r = csv.DictReader(f)
        for row in r:
            rows.append((float(row["t"]), float(row[body + ".z"]), float(row[body + ".vz"])))
    return rows


def demlab_steps(rows, dt, nsteps):
    """The samples at t = k dt, k = 0..nsteps (z, vz), from a --sample dt run."""
    out = []
    for t, z, vz in rows:
        k = round(t / dt)
        if abs(t - k * dt) <= 1e-9 * dt and k == len(out) and k <= nsteps:
            out.append((z, vz))
    if len(out) != nsteps + 1:
        sys.exit("run_peers: demlab wrote %d step samples, expected %d" % (len(out), nsteps + 1))
    return out


def score(steps, sc, ref, dt):
    """Errors of a step-wise trajectory (z, vz per step) against the reference."""
    n = len(steps) - 1
    z, vz = steps[-1]
    g = sc["g"]
    # Free flight after the contact: v^2/2 + g (z - R) is invariant (and velocity
    # Verlet keeps it exactly under constant gravity), so the rebound speed at
    # the touching height follows from the last step.
    rebound = math.sqrt(vz * vz + 2 * g * (z - sc["R"]))
    overlap = max(sc["R"] - s[0] for s in steps)
    t = n * dt
    zr, vr = ref["ballistic"](t)
    return {
        "steps": n,
        "rebound_speed": rebound,
        "restitution_err": rebound / ref["impact_speed"] - ref["restitution"],
        "max_overlap": overlap,
        "max_overlap_err_rel": overlap / ref["max_overlap"] - 1,
        "final_z_err": z - zr,
        "final_vz_err": vz - vr,
    }


def reference(demlab, out, sc, scene, tag):
    d = os.path.join(out, "reference" + tag)
    run([demlab, "reference", scene, "-o", d])
    with open(os.path.join(d, "summary.json")) as f:
        c = json.load(f)["contacts"]
    if len(c) != 1:
        sys.exit("run_peers: the reference has %d contact episodes, expected 1" % len(c))
    c = c[0]
    rows = read_demlab_traj(os.path.join(d, "trajectory.csv"), sc["body"])
    te, ze, ve = rows[-1]
    if te < c["separation"]:
        sys.exit("run_peers: the scene ends inside the contact")
    g = sc["g"]

    def ballistic(t):  # exact in the free flight after the separation
        s = t - te
        return ze + ve * s - 0.5 * g * s * s, ve - g * s

    return {
        "t_c": c["duration"],
        "separation": c["separation"],
        "impact_speed": c["impact_speed"],
        "restitution": c["restitution"],
        "max_overlap": c["max_overlap"],
        "ballistic": ballistic,
    }


def accuracy(demlab, liggghts, out, sc, ref, ratios, scene, e, tag):
    rows = []
    for a in ratios:
        dt = ref["t_c"] / a
        n = int(math.floor(sc["end_time"] / dt))
        if n * dt < ref["separation"]:
            sys.exit("run_peers: dt = t_c/%g ends before the separation" % a)
        dd = os.path.join(out, "demlab-verlet-tc%g%s" % (a, tag))
        _, wd = run([demlab, "run", scene, "--method", "verlet", "--dt", repr(dt),
                     "--sample", repr(dt), "-o", dd])
        dsteps = demlab_steps(read_demlab_traj(os.path.join(dd, "trajectory.csv"), sc["body"]),
                              dt, n)
        ld = os.path.join(out, "liggghts-tc%g%s" % (a, tag))
        os.makedirs(ld, exist_ok=True)
        with open(os.path.join(ld, "in.bounce"), "w") as f:
            f.write(lg.script(sc, dt, n, dump=True, e=e))
        log, wl = run([liggghts, "-in", "in.bounce", "-log", "none"], cwd=ld)
        lsteps = lg.read_dump(os.path.join(ld, "traj.dump"))
        if len(lsteps) != n + 1:
            sys.exit("run_peers: LIGGGHTS wrote %d steps, expected %d" % (len(lsteps), n + 1))
        dz = max(abs(p[0] - q[0]) for p, q in zip(lsteps, dsteps))
        dv = max(abs(p[1] - q[1]) for p, q in zip(lsteps, dsteps))
        # The explanation, by experiment: a 1-D Verlet whose closing-kick dashpot sees
        # v_{n+1/2} ("half") or the predicted v_n + dt a_n ("predicted").
        half = vv.run(sc, dt, n, lg.tsuji_a(e), "half")
        pred = vv.run(sc, dt, n, lg.tsuji_a(e), "predicted")
        for code, st in (("liggghts", lsteps), ("demlab-verlet", dsteps)):
            r = {"code": code, "restitution_set": e, "ratio": a, "dt": dt}
            r.update(score(st, sc, ref, dt))
            r["max_dz_between_codes"] = dz
            r["max_dvz_between_codes"] = dv
            r["max_dz_to_half_v_verlet"] = vv.max_diff(st, half)
            r["max_dz_to_predicted_v_verlet"] = vv.max_diff(st, pred)
            rows.append(r)
    return rows


def neighbour_experiment(demlab, liggghts, out, sc, ref):
    """LIGGGHTS with an unsafe neighbour list: skin 10 um, rebuilt every 20 steps unchecked.

    A primitive wall only sees the atoms in its neighbour list, so a contact
    that begins between two rebuilds is found late, at a larger overlap.
    """
    dt = ref["t_c"] / 50
    n = int(math.floor(sc["end_time"] / dt))
    ld = os.path.join(out, "liggghts-tc50-unsafe-neighbour")
    os.makedirs(ld, exist_ok=True)
    with open(os.path.join(ld, "in.bounce"), "w") as f:
        f.write(lg.script(sc, dt, n, dump=True, skin=1e-5,
                          neigh_modify="delay 0 every 20 check no"))
    run([liggghts, "-in", "in.bounce", "-log", "none"], cwd=ld)
    st = lg.read_dump(os.path.join(ld, "traj.dump"))
    r = {"code": "liggghts, skin 1e-5 m, neigh_modify every 20 check no", "ratio": 50, "dt": dt}
    r.update(score(st, sc, ref, dt))
    return r


def timing(demlab, liggghts, out, sc, ref, nsteps, counts, repeat):
    """Median over `repeat` runs of each code's loop and process wall time."""
    rows = []
    dt = ref["t_c"] / 50
    for nb in counts:
        d = os.path.join(out, "timing-n%d" % nb)
        os.makedirs(d, exist_ok=True)
        spheres = lg.grid(sc, nb)
        scene = os.path.join(d, "scene.toml")
        with open(scene, "w") as f:
            f.write(lg.demlab_scene(sc, spheres, nsteps * dt))
        with open(os.path.join(d, "in.bounce"), "w") as f:
            f.write(lg.script(sc, dt, nsteps, dump=False, spheres=spheres))
        lt, ddt = [], []
        for _ in range(repeat):
            log, wl = run([liggghts, "-in", "in.bounce", "-log", "none"], cwd=d)
            with open(os.path.join(d, "liggghts.out"), "w") as f:
                f.write(log)
            lt.append((lg.loop_time(log), wl))
            _, wd = run([demlab, "run", scene, "--method", "verlet", "--dt", repr(dt),
                         "--sample", repr(nsteps * dt), "-o", os.path.join(d, "demlab")])
            with open(os.path.join(d, "demlab", "summary.json")) as f:
                cost = json.load(f)["cost"]
            if cost["steps"] != nsteps:
                sys.exit("run_peers: demlab took %d steps, expected %d" % (cost["steps"], nsteps))
            ddt.append((cost["wall_s"], wd))
        for code, times in (("liggghts", lt), ("demlab-verlet", ddt)):
            loop_s = statistics.median(t[0] for t in times)
            rows.append({"code": code, "spheres": nb, "steps": nsteps, "dt": dt,
                         "repeats": repeat, "loop_s": loop_s,
                         "process_s": statistics.median(t[1] for t in times),
                         "ns_per_step": 1e9 * loop_s / nsteps,
                         "ns_per_sphere_step": 1e9 * loop_s / nsteps / nb})
    return rows


def write_csv(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)


def write_md(path, cmd, cases, unsafe, tim):
    L = ["# demlab against LIGGGHTS: peer_hertz_bounce", "", "Command: `%s`" % cmd]
    for title, ref, acc in cases:
        L += ["", "## " + title, "",
              "Reference (demlab reference): t_c = %.10g s, impact %.10g m/s, restitution "
              "%.12g, max overlap %.10g m." % (ref["t_c"], ref["impact_speed"],
                                              ref["restitution"], ref["max_overlap"]), "",
              "| code | dt | steps | restitution error | max overlap error (rel.) | "
              "z error at last step (m) | vz error (m/s) | max abs(dz) between codes (m) | "
              "max abs(dz) to 1-D Verlet, v_{n+1/2} in force | same, predicted v |",
              "|---|---|---|---|---|---|---|---|---|---|"]
        for r in acc:
            L.append("| %s | t_c/%g | %d | %.3e | %.3e | %.3e | %.3e | %.2e | %.2e | %.2e |" % (
                r["code"], r["ratio"], r["steps"], r["restitution_err"],
                r["max_overlap_err_rel"], r["final_z_err"], r["final_vz_err"],
                r["max_dz_between_codes"], r["max_dz_to_half_v_verlet"],
                r["max_dz_to_predicted_v_verlet"]))
    r = unsafe
    L += ["", "## LIGGGHTS with an unsafe neighbour list (undamped, dt = t_c/50)", "",
          "| code | rebound speed (m/s) | restitution error | max overlap error (rel.) | "
          "z error at last step (m) |", "|---|---|---|---|---|",
          "| %s | %.6g | %.3e | %.3e | %.3e |" % (r["code"], r["rebound_speed"],
                                                r["restitution_err"], r["max_overlap_err_rel"],
                                                r["final_z_err"])]
    L += ["", "Wall time (dt = t_c/50, no per-step output, median of %d runs; loop: LIGGGHTS' "
          "`Loop time`, demlab's summary.json cost.wall_s; process: the whole command):"
          % tim[0]["repeats"], "",
          "| code | spheres | steps | loop (s) | process (s) | ns per step | ns per sphere-step |",
          "|---|---|---|---|---|---|---|"]
    for r in tim:
        L.append("| %s | %d | %d | %.4g | %.4g | %.4g | %.4g |" % (
            r["code"], r["spheres"], r["steps"], r["loop_s"], r["process_s"], r["ns_per_step"],
            r["ns_per_sphere_step"]))
    with open(path, "w") as f:
        f.write("\n".join(L) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--demlab", default=os.path.join(ROOT, "build", "release", "demlab"))
    ap.add_argument("--liggghts", default="liggghts")
    ap.add_argument("-o", "--output", default=os.path.join(ROOT, "out", "peers"))
    ap.add_argument("--ratios", default="20,50,200", help="steps per collision, comma-separated")
    ap.add_argument("--timing-steps", type=int, default=100000)
    ap.add_argument("--timing-n", type=int, default=1000, help="spheres in the many-sphere timing")
    ap.add_argument("--repeat", type=int, default=3, help="timing runs per code (median)")
    ap.add_argument("--damped", type=float, default=0.9,
                    help="LIGGGHTS coefficientRestitution of the damped case (demlab: tsuji, "
                    "a = -sqrt(5) beta); 1 skips it")
    a = ap.parse_args()
    liggghts = shutil.which(a.liggghts)
    if liggghts is None:
        die("LIGGGHTS ('%s') is not installed or not on PATH: the peer is optional; "
            "install it with `apt-get install liggghts` (Debian) or pass --liggghts PATH"
            % a.liggghts)
    if not (os.path.isfile(a.demlab) and os.access(a.demlab, os.X_OK)):
        die("--demlab: '%s' is not an executable (build demlab first: cmake --preset release "
            "&& cmake --build --preset release)" % a.demlab)
    try:
        ratios = [float(x) for x in a.ratios.split(",")]
    except ValueError:
        die("--ratios: expected comma-separated numbers, got '%s'" % a.ratios)
    if any(r <= 0 for r in ratios):
        die("--ratios: every ratio must be > 0, got '%s'" % a.ratios)
    if not 0 < a.damped <= 1:
        die("--damped: expected a restitution in (0, 1], got %r" % a.damped)
    if a.timing_steps < 1 or a.timing_n < 1 or a.repeat < 1:
        die("--timing-steps, --timing-n and --repeat must be >= 1")
    os.makedirs(a.output, exist_ok=True)
    sc = lg.read_scene(SCENE)
    ref = reference(a.demlab, a.output, sc, SCENE, "")
    cases = [("Undamped Hertz (coefficientRestitution 1; demlab hertz)", ref,
              accuracy(a.demlab, liggghts, a.output, sc, ref, ratios, SCENE, 1.0, ""))]
    if a.damped != 1:
        tag = "-e%g" % a.damped
        scene = os.path.join(a.output, "peer_hertz_bounce%s.toml" % tag)
        with open(scene, "w") as f:
            f.write(lg.demlab_scene(sc, [(0.0, 0.0)], sc["end_time"], a.damped))
        dref = reference(a.demlab, a.output, sc, scene, tag)
        cases.append(("Damped Hertz (coefficientRestitution %g; demlab tsuji, a = %.6g)"
                      % (a.damped, lg.tsuji_a(a.damped)), dref,
                      accuracy(a.demlab, liggghts, a.output, sc, dref, ratios, scene, a.damped,
                               tag)))
    unsafe = neighbour_experiment(a.demlab, liggghts, a.output, sc, ref)
    tim = timing(a.demlab, liggghts, a.output, sc, ref, a.timing_steps, [1, a.timing_n],
                 a.repeat)
    write_csv(os.path.join(a.output, "peers.csv"), [r for c in cases for r in c[2]])
    write_csv(os.path.join(a.output, "timing.csv"), tim)
    cmd = "scripts/peers/run_peers.py " + " ".join(sys.argv[1:])
    write_md(os.path.join(a.output, "peers.md"), cmd.strip(), cases, unsafe, tim)
    with open(os.path.join(a.output, "peers.md")) as f:
        print(f.read())


if __name__ == "__main__":
    main()
