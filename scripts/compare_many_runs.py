#!/usr/bin/env python3
"""Compares many-body run folders with a reference folder (docs/table-method.md, "Many bodies").

usage: compare_many_runs.py REF RUN [RUN ...] [--box L]

REF and each RUN are output folders of `demlab reference` / `demlab run` on the
same scene (trajectory.csv up to 64 bodies, energy.csv, summary.json). For each
run, prints: the largest position error over the bodies at each of the first
samples (periodic axes of length L unwrapped by the minimum image), the largest
difference of the kinetic energy from the reference's over the samples relative
to its initial value, and the episode statistics (count, median restitution,
median and max of the largest overlap) beside the reference's."""
import csv
import json
import math
import sys


def read_csv(path):
    with open(path) as f:
        r = csv.reader(f)
        head = next(r)
        rows = [[float(x) for x in row] for row in r]
    return head, rows


def positions(head, rows):
    cols = [i for i, h in enumerate(head) if h.endswith(".x")]
    return [[(row[c], row[c + 1], row[c + 2]) for c in cols] for row in rows]


def image_distance(p, q, box):
    """|p - q|, each axis unwrapped by the minimum image when box (L) is given."""
    d = [p[i] - q[i] for i in range(3)]
    if box:
        d = [x - box * round(x / box) for x in d]
    return math.sqrt(sum(x * x for x in d))


def main():
    a = sys.argv[1:]
    box = None
    if "--box" in a:
        k = a.index("--box")
        box = float(a[k + 1])
        del a[k : k + 2]
    if len(a) < 2:
        print(__doc__)
        return 2
    ref, runs = a[0], a[1:]
    rh, rr = read_csv(f"{ref}/trajectory.csv")
    rp = positions(rh, rr)
    eh, er = read_csv(f"{ref}/energy.csv")
    ki = eh.index("kinetic")
    rs = json.load(open(f"{ref}/summary.json"))["contact_statistics"]

    def stats(s):
        return (f"{s['count']} episodes, e median {s['restitution']['median']:.6f}, "
                f"overlap median {s['max_overlap']['median']:.4e} max {s['max_overlap']['max']:.4e}")

    print(f"reference: {stats(rs)}")
    for run in runs:
        h, r = read_csv(f"{run}/trajectory.csv")
        p = positions(h, r)
        errs = []
        for s in range(min(len(p), len(rp))):
            worst = 0.0
            for q, w in zip(p[s], rp[s]):
                worst = max(worst, image_distance(q, w, box))
            errs.append(worst)
        h2, e2 = read_csv(f"{run}/energy.csv")
        k2 = h2.index("kinetic")
        de = max(abs(x[k2] - y[ki]) for x, y in zip(e2, er)) / er[0][ki]
        s = json.load(open(f"{run}/summary.json"))
        st = s["contact_statistics"]
        cost = s["cost"]
        print(f"{run}: position error at samples 1..4 "
              + ", ".join(f"{x:.2e}" for x in errs[1:5])
              + f" m; kinetic energy {de:.2e} of K(0); {stats(st)}; "
              f"{cost.get('particle_steps_per_s', 0):.3g} particle-steps/s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
