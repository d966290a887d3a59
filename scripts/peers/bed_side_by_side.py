#!/usr/bin/env python3
"""LIGGGHTS and demlab on the settled bed, their timed runs interleaved round
by round: the ratio of two codes measured in one sitting, with a burst of
load on the machine falling on both alike.

LIGGGHTS restarts from the settled state of an earlier bed_throughput.py run
(its folder OUT/n<N>-mu<MU> holds settled.data and in.timed); demlab runs its
benchmark (bench/bench_granular.cpp, one benchmark per process, each from its
own settle, or from the cache DEMLAB_BENCH_SETTLED names). Each round runs
LIGGGHTS then demlab (then demlab then LIGGGHTS in the next round), each on
one core under `chrt -f 50` with --chrt. Prints each run's ns per
particle-step, each code's median and best, and the ratio of the medians and
of the bests; writes OUT_DIR/side_by_side.json when -o is given.

    scripts/peers/bed_side_by_side.py --liggghts-dir out/peers-bed-friction-1e5/n100000-mu0.5 \\
        --bench build/release/bench/bench_granular --filter 'BM_bed_friction/100000/1/' \\
        [--rounds 3] [--chrt] [--liggghts liggghts] [-o OUT_DIR]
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
import bed_throughput as bt  # noqa: E402


def die(msg):
    print("bed_side_by_side: " + msg, file=sys.stderr)
    sys.exit(2)


def demlab_run(bench, flt, chrt):
    cmd = (["chrt", "-f", "50"] if chrt else []) + [bench, f"--benchmark_filter={flt}"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        die(f"{bench} failed (exit {r.returncode}): {r.stderr.strip()}")
    ns = re.findall(r"\bns_per_particle_step=([0-9.eE+-]+)([kM]?)", r.stdout)
    if len(ns) != 1:
        die(f"{bench}: expected one benchmark for filter '{flt}', found {len(ns)}")
    value, unit = ns[0]
    return float(value) * {"": 1, "k": 1e3, "M": 1e6}[unit]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--liggghts-dir", required=True,
                    help="a bed_throughput.py folder n<N>-mu<MU> (settled.data, in.timed)")
    ap.add_argument("--bench", required=True, help="demlab's bench_granular")
    ap.add_argument("--filter", required=True, help="the demlab benchmark, e.g. "
                    "'BM_bed_friction/100000/1/'")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--chrt", action="store_true", help="each run under chrt -f 50")
    ap.add_argument("--liggghts", default="liggghts")
    ap.add_argument("-o", "--output", default=None)
    a = ap.parse_args()
    d = a.liggghts_dir
    for f in ("settled.data", "in.timed"):
        if not os.path.isfile(os.path.join(d, f)):
            die(f"--liggghts-dir {d}: no {f} (a folder bed_throughput.py wrote)")
    m = re.search(r"n(\d+)-mu", os.path.basename(os.path.normpath(d)))
    if not m:
        die(f"--liggghts-dir {d}: expected a folder named n<N>-mu<MU>")
    n = int(m.group(1))
    steps = re.findall(r"^run (\d+)", open(os.path.join(d, "in.timed")).read(), re.M)
    if len(steps) != 1:
        die(f"--liggghts-dir {d}: in.timed should hold one 'run N'")
    steps = int(steps[0])
    if a.rounds < 1:
        die("--rounds must be at least 1")
    exe = shutil.which(a.liggghts)
    if exe is None:
        die(f"--liggghts {a.liggghts}: not found")
    if a.chrt:
        exe_cmd = ["chrt", "-f", "50", exe]
    else:
        exe_cmd = [exe]
    os.environ["OMP_NUM_THREADS"] = "1"
    lig, dem = [], []
    for r in range(a.rounds):
        order = ("liggghts", "demlab") if r % 2 == 0 else ("demlab", "liggghts")
        for who in order:
            if who == "liggghts":
                cmd = exe_cmd + ["-in", "in.timed", "-log", "none"]
                out, _, _ = bt.liggghts(cmd, d, f"side-{r}.out")
                f = bt.last_run(out)
                if f["atoms"] != n or f["steps"] != steps:
                    die(f"LIGGGHTS ran {f['atoms']} atoms for {f['steps']} steps")
                lig.append(1e9 * f["loop_s"] / (n * steps))
                print(f"round {r + 1}: LIGGGHTS {lig[-1]:.1f} ns (load {os.getloadavg()[0]:.1f})",
                      file=sys.stderr, flush=True)
            else:
                dem.append(demlab_run(a.bench, a.filter, a.chrt))
                print(f"round {r + 1}: demlab {dem[-1]:.1f} ns (load {os.getloadavg()[0]:.1f})",
                      file=sys.stderr, flush=True)
    res = {
        "n": n, "liggghts_steps": steps, "filter": a.filter, "rounds": a.rounds,
        "liggghts_ns": lig, "demlab_ns": dem,
        "liggghts_median": statistics.median(lig), "demlab_median": statistics.median(dem),
        "ratio_of_medians": statistics.median(lig) / statistics.median(dem),
        "ratio_of_bests": min(lig) / min(dem),
        "ratio_per_round": [x / y for x, y in zip(lig, dem)],
    }
    print(f"N = {n}: LIGGGHTS median {res['liggghts_median']:.1f} ns (best {min(lig):.1f}), "
          f"demlab median {res['demlab_median']:.1f} ns (best {min(dem):.1f}): "
          f"{res['ratio_of_medians']:.2f}x by the medians, {res['ratio_of_bests']:.2f}x by the "
          f"bests; per round " + " ".join(f"{x:.2f}x" for x in res["ratio_per_round"]))
    if a.output:
        os.makedirs(a.output, exist_ok=True)
        with open(os.path.join(a.output, "side_by_side.json"), "w") as f:
            json.dump(res, f, indent=1)


if __name__ == "__main__":
    main()
