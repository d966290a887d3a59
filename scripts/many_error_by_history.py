#!/usr/bin/env python3
"""Splits a many-body run's position error by the bodies' contact history
(docs/table-method.md, section 9, "Where the gas's first order comes from").

usage: many_error_by_history.py REF RUN [RUN ...] [--at T] [--box L]

REF is a `demlab reference` output folder (events.csv, trajectory.csv), each
RUN a `demlab run` folder of the same scene. From REF's events, the contact
episodes that start before T (default 0.001 s); a body is "touched" when it
is in two episodes at once (a simultaneous contact) or later collides with a
touched body. For each run, the largest position error at the sample
nearest T (periodic axes of length L unwrapped by the minimum image) over
the bodies that collided only in single contacts, over the touched ones, and
over those that never collided."""
import csv
import math
import sys

from compare_many_runs import image_distance, read_csv


def episodes(ref):
    start, out = {}, []
    for e in csv.DictReader(open(f"{ref}/events.csv")):
        key, t = (e["a"], e["b"]), float(e["t"])
        if e["kind"] == "onset":
            start[key] = t
        elif e["kind"] == "separation" and key in start:
            out.append((start.pop(key), t, key))
    out += [(t0, math.inf, key) for key, t0 in start.items()]
    return sorted(out)


def touched_bodies(eps, T):
    eps = [e for e in eps if e[0] < T]
    since = {}  # body -> time from which it is touched
    for n, (a0, a1, ka) in enumerate(eps):
        for b0, b1, kb in eps[n + 1 :]:
            if set(ka) & set(kb) and a0 < b1 and b0 < a1:
                for x in set(ka) | set(kb):
                    since[x] = min(since.get(x, math.inf), max(a0, b0))
    changed = True
    while changed:  # carried on by later collisions with a touched body
        changed = False
        for t0, t1, (a, b) in eps:
            t = min(since.get(a, math.inf), since.get(b, math.inf))
            if t < t1:
                for x in (a, b):
                    if since.get(x, math.inf) > max(t, t0):
                        since[x] = max(t, t0)
                        changed = True
    return set(since), {x for e in eps for x in e[2]}


def positions_at(run, T):
    head, rows = read_csv(f"{run}/trajectory.csv")
    row = min(rows, key=lambda r: abs(r[0] - T))
    return {h[:-2]: [row[c + k] for k in range(3)]
            for c, h in enumerate(head) if h.endswith(".x")}


def main():
    a = sys.argv[1:]
    T, box = 0.001, None
    for flag in ("--at", "--box"):
        if flag in a:
            k = a.index(flag)
            if flag == "--at":
                T = float(a[k + 1])
            else:
                box = float(a[k + 1])
            del a[k : k + 2]
    if len(a) < 2:
        print(__doc__)
        return 2
    ref, runs = a[0], a[1:]
    touched, collided = touched_bodies(episodes(ref), T)
    single = collided - touched
    p_ref = positions_at(ref, T)
    print(f"{len(single)} bodies in single contacts only, {len(touched)} touched by "
          f"simultaneous contacts, {len(p_ref) - len(collided)} never collided (before {T} s)")
    for run in runs:
        p = positions_at(run, T)
        err = {b: image_distance(x, p_ref[b], box) for b, x in p.items()}
        worst = lambda s: max((err[b] for b in s), default=0.0)
        print(f"{run}: single {worst(single):.3g} m, touched {worst(touched):.3g} m, "
              f"never collided {worst(set(err) - collided):.3g} m")
    return 0


if __name__ == "__main__":
    sys.exit(main())
