#!/usr/bin/env python3
"""Two or more builds of one Google Benchmark side by side: the binaries run
in turn, round after round (one process per run, so that a burst of load on
the machine falls on all of them alike), and a counter of each run is
collected; prints each binary's runs, median and best, and the medians'
ratio to the first binary's.

    scripts/bench_ab.py --filter 'BM_bed_friction/10000/1/' --rounds 6 \\
        [--counter ns_per_particle_step] [--chrt] OLD/bench_granular NEW/bench_granular

With --chrt each run is under `chrt -f 50` (real-time priority, as the
docs' figures). Set DEMLAB_BENCH_SETTLED to a folder to cache the beds'
settled states between runs (bench/bench_granular.cpp).
"""
import argparse
import re
import statistics
import subprocess
import sys


def run_once(exe, flt, counter, chrt):
    cmd = (["chrt", "-f", "50"] if chrt else []) + [exe, f"--benchmark_filter={flt}"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"bench_ab: {exe} failed (exit {r.returncode}): {r.stderr.strip()}")
    found = re.findall(rf"\b{re.escape(counter)}=([0-9.eE+-]+)([kMGmunµ]?)", r.stdout)
    if len(found) != 1:
        sys.exit(f"bench_ab: {exe}: expected one '{counter}' in the output of filter '{flt}', "
                 f"found {len(found)}")
    scale = {"": 1, "k": 1e3, "M": 1e6, "G": 1e9, "m": 1e-3, "u": 1e-6, "µ": 1e-6, "n": 1e-9}
    value, unit = found[0]
    return float(value) * scale[unit]


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("binaries", nargs="+")
    p.add_argument("--filter", required=True, help="one benchmark (its full name)")
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--counter", default="ns_per_particle_step")
    p.add_argument("--chrt", action="store_true", help="run each under chrt -f 50")
    a = p.parse_args()
    if a.rounds < 1:
        sys.exit("bench_ab: --rounds must be at least 1")
    if len(set(a.binaries)) != len(a.binaries):
        sys.exit("bench_ab: a binary is named twice (copy it to compare it with itself)")
    runs = {b: [] for b in a.binaries}
    for r in range(a.rounds):
        order = a.binaries if r % 2 == 0 else list(reversed(a.binaries))
        for b in order:
            runs[b].append(run_once(b, a.filter, a.counter, a.chrt))
            print(f"round {r + 1}: {b}: {runs[b][-1]:.4g}", file=sys.stderr, flush=True)
    first = statistics.median(runs[a.binaries[0]])
    print(f"{a.filter} {a.counter}, {a.rounds} rounds")
    for b in a.binaries:
        med = statistics.median(runs[b])
        print(f"{b}: median {med:.4g}, best {min(runs[b]):.4g}, worst {max(runs[b]):.4g}; "
              f"median / first's {med / first:.4f}; runs " +
              " ".join(f"{v:.4g}" for v in runs[b]))


if __name__ == "__main__":
    main()
