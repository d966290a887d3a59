#!/usr/bin/env python3
"""Many-body throughput of LIGGGHTS (and demlab when it runs the scene) on a settled bed.

The scene (scripts/peers/bed_scene.py, docs/peers.md "Settled bed
throughput"): N spheres of radius 1 mm on demlab's lattice fill, about 10
layers deep in a box periodic in x and y, on a floor, damped Hertz
(restitution 0.9, frictionless), dt = t_c/50 of a sphere pair at 1 m/s.

Per N: one LIGGGHTS run settles the lattice for --settle seconds (not timed;
it ends with write_data), then --repeat runs restart from that state and run
--steps steps each (timed). From LIGGGHTS' own output it reads the loop time
(particle-steps/s = N steps / loop time), the share of the `Neigh` row, the
neighbour-list builds and `Memory usage per processor`; the peak RSS of each
run comes from wait4(). Medians over the repeats. With --mpi K the timed
phase also runs under `mpirun -np K`. With --demlab PATH it writes the same
bed as a demlab scene ([[fill]] lattice, the same bodies bit for bit) and
runs `demlab run SCENE --method verlet --dt DT --threads 1 --trajectory
none` for the whole settle + timed span, reading cost.particle_steps_per_s
from summary.json; when demlab refuses the scene, that is recorded and the
run carries on.

Writes OUT/liggghts_bed.csv and OUT/liggghts_bed.md (default OUT:
out/peers-bed), and per N the bodies (bodies.csv at t = 0, settled.csv after
settling), the LIGGGHTS inputs and outputs and the demlab scene. Standard
library only. Exit 2 when LIGGGHTS is missing or a flag is bad.

With --mu 0,0.5 each size runs frictionless and with Coulomb friction 0.5
(LIGGGHTS `tangential history`; demlab `mu`, `tangential = "mindlin"`),
their timed runs interleaved; --same-start times the frictional model from
the frictionless settled state (docs/peers.md, "Friction: LIGGGHTS on the
settled bed").

    scripts/peers/bed_throughput.py [--sizes 1000,10000] [--steps 5000] [--settle 0.05]
        [--repeat 3] [--mpi 0] [--mu 0[,0.5]] [--same-start] [--demlab PATH]
        [--liggghts PATH] [-o OUT]
"""

import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
import bed_report  # noqa: E402
import bed_scene as bs  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def die(msg):
    print("bed_throughput: " + msg, file=sys.stderr)
    sys.exit(2)


def run(cmd, cwd, log):
    """Run cmd with OMP_NUM_THREADS=1, stdout+stderr to cwd/log.

    Returns (returncode, output, peak RSS in MB, CPU seconds user + system) of the process.
    """
    env = dict(os.environ, OMP_NUM_THREADS="1")
    with open(os.path.join(cwd, log), "w") as f:
        p = subprocess.Popen(cmd, cwd=cwd, stdout=f, stderr=subprocess.STDOUT, env=env)
        _, status, ru = os.wait4(p.pid, 0)
    p.returncode = os.waitstatus_to_exitcode(status)
    with open(os.path.join(cwd, log)) as f:
        out = f.read()
    return p.returncode, out, ru.ru_maxrss / 1024.0, ru.ru_utime + ru.ru_stime  # maxrss: kB


def liggghts(cmd, cwd, log):
    rc, out, rss, cpu = run(cmd, cwd, log)
    if rc != 0 or "ERROR" in out:
        sys.exit("bed_throughput: LIGGGHTS failed (%d), see %s" % (rc, os.path.join(cwd, log)))
    return out, rss, cpu


def last_run(out):
    """Figures of the last `run` in a LIGGGHTS output."""
    loops = re.findall(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) "
                       r"atoms", out)
    if not loops:
        sys.exit("bed_throughput: no 'Loop time' line in the LIGGGHTS output")
    loop, procs, steps, atoms = loops[-1]
    tail = out[out.rfind("Loop time of"):]

    def share(row):
        m = re.search(r"^%s\s+time \(%%\) = [0-9.eE+-]+ \(([0-9.eE+-]+)\)" % row, tail, re.M)
        return float(m.group(1)) if m else float("nan")

    mem = re.findall(r"Memory usage per processor = ([0-9.eE+-]+) Mbytes", out)
    builds = re.search(r"Neighbor list builds = (\d+)", tail)
    dangerous = re.search(r"Dangerous builds = (\d+)", tail)
    neighs = re.search(r"Ave neighs/atom = ([0-9.eE+-]+)", tail)
    return {"loop_s": float(loop), "procs": int(procs), "steps": int(steps),
            "atoms": int(atoms), "neigh_pct": share("Neigh"), "pair_pct": share("Pair"),
            "comm_pct": share("Comm"), "other_pct": share("Other"),
            "memory_mb": float(mem[-1]) if mem else float("nan"),
            "builds": int(builds.group(1)) if builds else -1,
            "dangerous": int(dangerous.group(1)) if dangerous else -1,
            "neighs_per_atom": float(neighs.group(1)) if neighs else float("nan")}


def read_data_bodies(path):
    """(x, y, z, vx, vy, vz) by atom id from a LIGGGHTS write_data file (atom_style granular)."""
    pos, vel, sec = {}, {}, None
    with open(path) as f:
        for line in f:
            w = line.split()
            if len(w) == 1 and w[0] in ("Atoms", "Velocities"):
                sec = w[0]
            elif len(w) >= 7 and sec == "Atoms":
                pos[int(w[0])] = tuple(float(v) for v in w[4:7])
            elif len(w) >= 7 and sec == "Velocities":
                vel[int(w[0])] = tuple(float(v) for v in w[1:4])
    return [pos[i] + vel[i] for i in sorted(pos)]


def prepare(exe, d, lay, dt, settle_steps, steps, mu, settled_from=None):
    """Settle the lattice in d (not timed; or, with settled_from, take that directory's
    settled state instead) and write the timed input; returns the settling run's figures
    (None when not settled here) and the CPU time of the timed input with `run 0`
    (start-up, read_data, setup), which is taken off a timed run's to leave the CPU time
    of the steps."""
    s = None
    if settled_from is None:
        with open(os.path.join(d, "data.bed"), "w") as f:
            f.write(bs.liggghts_data(lay))
        bs.write_bodies_csv(os.path.join(d, "bodies.csv"), lay)
        settle = bs.liggghts_script(dt, ["# settling, not timed", "run %d" % settle_steps,
                                         "write_data settled.data"], mu=mu)
        with open(os.path.join(d, "in.settle"), "w") as f:
            f.write(settle)
        out, _, _ = liggghts([exe, "-in", "in.settle", "-log", "none"], d, "settle.out")
        s = last_run(out)
    else:
        shutil.copyfile(os.path.join(settled_from, "settled.data"),
                        os.path.join(d, "settled.data"))
    bs.write_bodies_csv(os.path.join(d, "settled.csv"),
                        dict(lay, bodies=read_data_bodies(os.path.join(d, "settled.data"))))
    with open(os.path.join(d, "in.timed"), "w") as f:
        f.write(bs.liggghts_script(dt, ["run %d" % steps], data="settled.data", mu=mu))
    with open(os.path.join(d, "in.startup"), "w") as f:
        f.write(bs.liggghts_script(dt, ["run 0"], data="settled.data", mu=mu))
    _, _, cpu0 = liggghts([exe, "-in", "in.startup", "-log", "none"], d, "startup.out")
    return s, cpu0


def timed_run(exe, d, n, steps, procs, k):
    """One timed run of d/in.timed on `procs` processes: its figures (last_run) with the
    process's peak RSS, CPU time and the 1-minute load at its start."""
    cmd = [exe, "-in", "in.timed", "-log", "none"]
    if procs > 1:
        # Unbound ranks that yield while they wait: on a machine shared with other
        # jobs, ranks pinned to a core and spinning in MPI ran 3x slower still.
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "--bind-to", "none",
               "--mca", "mpi_yield_when_idle", "1", "-np", str(procs)] + cmd
    load = os.getloadavg()
    out, rss, cpu = liggghts(cmd, d, "timed-np%d-%d.out" % (procs, k))
    r = last_run(out)
    if r["atoms"] != n or r["procs"] != procs or r["steps"] != steps:
        sys.exit("bed_throughput: %s: LIGGGHTS ran %d atoms on %d procs for %d steps"
                 % (d, r["atoms"], r["procs"], r["steps"]))
    r["rss_mb"], r["cpu_s"], r["load1"] = rss, cpu, load[0]
    return r


def summary(runs, n, steps, dt, procs, mu, s, cpu0, settle_steps):
    """One CSV row from the timed runs of one (N, mu, procs): medians, and the spread."""
    med = lambda key: statistics.median(r[key] for r in runs)  # noqa: E731
    loop = med("loop_s")
    rate = lambda work, t: work / t if t > 0 else float("nan")  # noqa: E731
    loops = [r["loop_s"] for r in runs]
    row = {
        "code": "liggghts", "bodies": n, "mu": mu, "procs": procs, "steps": steps, "dt": dt,
        "repeats": len(runs), "loop_s": loop, "particle_steps_per_s": rate(n * steps, loop),
        "particle_steps_per_s_per_core": rate(n * steps, loop * procs),
        # best and worst timed run, for the spread on a shared machine
        "best_particle_steps_per_s_per_core": rate(n * steps, min(loops) * procs),
        "worst_particle_steps_per_s_per_core": rate(n * steps, max(loops) * procs),
        "ns_per_particle_step": 1e9 * loop / (n * steps), "neigh_pct": med("neigh_pct"),
        "pair_pct": med("pair_pct"), "other_pct": med("other_pct"),
        "comm_pct": med("comm_pct"), "neighs_per_atom": med("neighs_per_atom"),
        "neighbour_builds": med("builds"),
        "dangerous_builds": max(r["dangerous"] for r in runs),
        "memory_mb_per_proc": med("memory_mb"),
        "memory_bytes_per_body": 1e6 * med("memory_mb") * procs / n,
        "load1_min": min(r["load1"] for r in runs), "load1_max": max(r["load1"] for r in runs),
        "start": "own settle" if s is not None else "frictionless settle",
        "status": "ok"}
    if s is not None:
        row.update({
            "settle_steps": settle_steps, "settle_loop_s": s["loop_s"],
            "settle_particle_steps_per_s": rate(n * settle_steps, s["loop_s"]),
            "settle_neigh_pct": s["neigh_pct"],
            # the span demlab runs (from the lattice through settling and the timed steps)
            "span_particle_steps_per_s": rate(n * (settle_steps + steps), s["loop_s"] + loop)})
    if procs == 1:  # wait4 sees mpirun, not its ranks
        # CPU time of the steps: less sensitive than the loop's wall time to
        # other jobs on a shared machine.
        row.update({"peak_rss_mb": med("rss_mb"), "process_cpu_s": med("cpu_s"),
                    "startup_cpu_s": cpu0,
                    "cpu_ns_per_particle_step": 1e9 * (med("cpu_s") - cpu0) / (n * steps)})
    return row


def settle_and_time(exe, dirs, lay, dt, settle_steps, steps, repeat, mpi, mus, same_start):
    """Per friction coefficient in mus (its own directory in dirs): settle, then the timed
    runs, interleaved across the coefficients (round k runs every mu once) so that a
    change of load on a shared machine falls on all of them alike. same_start: the
    frictional runs start from the frictionless bed's settled state (the same contacts)
    instead of settling with friction."""
    n = len(lay["bodies"])
    prep = {}
    for mu in mus:
        src = dirs[0.0] if same_start and mu > 0 else None
        prep[mu] = prepare(exe, dirs[mu], lay, dt, settle_steps, steps, mu, src)
    rows = []
    for procs in [1] + ([mpi] if mpi > 1 else []):
        runs = {mu: [] for mu in mus}
        for k in range(repeat):
            for mu in mus:
                runs[mu].append(timed_run(exe, dirs[mu], n, steps, procs, k))
        for mu in mus:
            rows.append(summary(runs[mu], n, steps, dt, procs, mu, *prep[mu], settle_steps))
    return rows


def demlab_side(exe, d, lay, dt, total_steps, repeat, mu):
    """demlab on the same bed (settle + timed span); a refusal is recorded, not fatal."""
    scene = os.path.join(d, "settled_bed.toml")
    with open(scene, "w") as f:
        f.write(bs.demlab_scene(lay, dt, total_steps, mu))
    row = {"code": "demlab-verlet", "bodies": len(lay["bodies"]), "mu": mu, "procs": 1,
           "steps": total_steps, "dt": dt, "repeats": 0}
    psps = []
    for k in range(repeat):
        # the code runs inside its folder: a relative --demlab path is the caller's
        cmd = [os.path.abspath(exe), "run", scene, "--method", "verlet", "--dt", repr(dt),
               "--threads", "1",
               "--trajectory", "none", "-o", os.path.join(d, "demlab")]
        rc, out, rss, _ = run(cmd, d, "demlab-%d.out" % k)
        if rc != 0:
            msg = " / ".join(x.strip() for x in out.strip().splitlines()[:2])
            row["status"] = "refused (exit %d): %s" % (rc, msg[:300].replace("|", "/"))
            return row
        with open(os.path.join(d, "demlab", "summary.json")) as f:
            cost = json.load(f).get("cost", {})
        if "particle_steps_per_s" not in cost:
            row["status"] = "ran, but summary.json cost has no particle_steps_per_s"
            return row
        psps.append(cost["particle_steps_per_s"])
        row["peak_rss_mb"] = rss
    row.update({"repeats": repeat, "particle_steps_per_s": statistics.median(psps),
                "particle_steps_per_s_per_core": statistics.median(psps),
                "ns_per_particle_step": 1e9 / statistics.median(psps),
                "status": "ok"})
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", default="1000,10000", help="sphere counts, comma-separated")
    ap.add_argument("--depth", type=float, default=10, help="layers of the bed (about)")
    ap.add_argument("--settle", type=float, default=0.05, help="settling time, s (not timed)")
    ap.add_argument("--steps", type=int, default=5000, help="steps of each timed run")
    ap.add_argument("--repeat", type=int, default=3, help="timed runs per size (median)")
    ap.add_argument("--mpi", type=int, default=0,
                    help="also time `mpirun -np K` (0: no MPI run)")
    ap.add_argument("--mu", default="0",
                    help="friction coefficients, comma-separated (0: frictionless, "
                    "tangential no_history; > 0: tangential history)")
    ap.add_argument("--same-start", action="store_true",
                    help="frictional runs start from the frictionless settled bed (needs 0 "
                    "in --mu)")
    ap.add_argument("--seed", type=int, default=1, help="the fill's seed (velocities)")
    ap.add_argument("--spread", type=float, default=0.1,
                    help="initial velocity components uniform in +-SPREAD m/s")
    ap.add_argument("--demlab", default=None, help="also run this demlab on the same bed")
    ap.add_argument("--liggghts", default="liggghts")
    ap.add_argument("-o", "--output", default=os.path.join(ROOT, "out", "peers-bed"))
    a = ap.parse_args()
    exe = shutil.which(a.liggghts)
    if exe is None:
        die("LIGGGHTS ('%s') is not installed or not on PATH: the peer is optional; install it "
            "with `apt-get install liggghts` (Debian 12) or pass --liggghts PATH" % a.liggghts)
    try:
        sizes = [int(x) for x in a.sizes.split(",")]
    except ValueError:
        die("--sizes: expected comma-separated integers, got '%s'" % a.sizes)
    if any(n < 1 for n in sizes):
        die("--sizes: every size must be >= 1, got '%s'" % a.sizes)
    if a.steps < 1 or a.repeat < 1 or not a.settle >= 0 or not a.depth >= 1:
        die("--steps and --repeat must be >= 1, --settle >= 0 s, --depth >= 1")
    if a.mpi < 0 or (a.mpi > 1 and shutil.which("mpirun") is None):
        die("--mpi %d: expected 0 or a process count with `mpirun` on PATH" % a.mpi)
    if not 0 <= a.spread < 1e3 or a.seed < 0:
        die("--spread: expected a speed in [0, 1e3) m/s; --seed: expected an integer >= 0")
    if a.demlab is not None and not (os.path.isfile(a.demlab) and os.access(a.demlab, os.X_OK)):
        die("--demlab: '%s' is not an executable" % a.demlab)
    try:
        mus = [float(x) for x in a.mu.split(",")]
    except ValueError:
        die("--mu: expected comma-separated numbers, got '%s'" % a.mu)
    if any(not 0 <= m < 1e3 for m in mus) or len(set(mus)) != len(mus):
        die("--mu: expected distinct friction coefficients >= 0, got '%s'" % a.mu)
    if a.same_start and 0.0 not in mus:
        die("--same-start: the frictional runs start from the frictionless bed: --mu must "
            "include 0, got '%s'" % a.mu)
    dt = bs.time_step()
    settle_steps = round(a.settle / dt)
    rows, lays = [], {}
    for n in sizes:
        # frictionless runs keep the directory they always had
        tail = "-same" if a.same_start else ""
        dirs = {mu: os.path.join(a.output, "n%d" % n + ("-mu%g%s" % (mu, tail) if mu > 0
                                                       else "")) for mu in mus}
        for d in dirs.values():
            os.makedirs(d, exist_ok=True)
        lay = lays[n] = bs.layout(n, a.depth, a.seed, a.spread)
        rows += settle_and_time(exe, dirs, lay, dt, settle_steps, a.steps, a.repeat, a.mpi,
                                mus, a.same_start)
        if a.demlab is not None:
            for mu in mus:
                rows.append(demlab_side(a.demlab, dirs[mu], lay, dt, settle_steps + a.steps,
                                        a.repeat, mu))
    cmd = "scripts/peers/bed_throughput.py " + " ".join(sys.argv[1:])
    print(bed_report.write_outputs(a.output, cmd.strip(), rows, lays, dt))


if __name__ == "__main__":
    main()
