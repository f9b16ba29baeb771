#!/usr/bin/env python3
"""Tables of perf/scaling.sh from its CSV: medians over the repetitions.

Usage: scaling_table.py results/scaling/scaling.csv

Per scene and size: balls, contacts per ball, ns per particle-step at 1 and 2 threads, the
2-thread speed-up, steps per second at 2 threads, the peak resident memory; then the weak
scaling spread (ns per particle-step from 1e4 to 1e6 balls) and the memory per ball: the
bytes the engine's per-ball and contact arrays hold (counted by the engine) at the largest
size, and the slopes of the resident memory after the run and of the peak resident memory
between the two largest sizes, which leave out the fixed cost of the process.
"""
import csv
import statistics
import sys
from collections import defaultdict


def main(path):
    runs = defaultdict(list)
    info = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            key = (row["scene"], int(row["N"]), int(row["threads"]))
            runs[key].append(float(row["pps"]))
            num = lambda c: int(row.get(c) or 0)  # noqa: E731 (columns of older CSVs: 0)
            info[(row["scene"], int(row["N"]))] = (float(row["contacts_per_ball"]),
                                                   num("peak_rss_bytes"), num("rss_bytes"),
                                                   num("ball_bytes"), num("contact_bytes"))
    scenes = sorted({k[0] for k in runs})
    for scene in scenes:
        sizes = sorted({k[1] for k in runs if k[0] == scene})
        print(f"\n### {scene}\n")
        print("| balls | contacts/ball | ns/particle-step, 1 thread | ns/particle-step, 2 threads "
              "| speed-up 1 -> 2 | steps/s, 2 threads | peak memory (MB) |")
        print("|---|---|---|---|---|---|---|")
        ns2 = {}
        for n in sizes:
            p1 = statistics.median(runs.get((scene, n, 1), [float("nan")]))
            p2 = statistics.median(runs.get((scene, n, 2), [float("nan")]))
            cpb, rss = info[(scene, n)][:2]
            ns2[n] = 1e9 / p2
            print(f"| {n} | {cpb:.2f} | {1e9 / p1:.1f} | {1e9 / p2:.1f} | {p2 / p1:.2f} | "
                  f"{p2 / n:.0f} | {rss / 2**20:.0f} |")
        big = [n for n in sizes if n >= 10000]
        if len(big) >= 2:
            lo, hi = min(ns2[n] for n in big), max(ns2[n] for n in big)
            print(f"\nweak scaling, 2 threads, {min(big)}-{max(big)} balls: ns/particle-step "
                  f"{lo:.1f}-{hi:.1f}, spread {100 * (hi - lo) / lo:.0f} % of the fastest")
        if len(sizes) >= 2:
            a, b = sizes[-2], sizes[-1]
            slope = lambda c: (info[(scene, b)][c] - info[(scene, a)][c]) / (b - a)  # noqa: E731
            _, _, _, balls, contacts = info[(scene, b)]
            if balls:
                print(f"memory per ball at {b} balls, counted: {(balls + contacts) / b:.0f} bytes "
                      f"({balls / b:.0f} ball arrays + {contacts / b:.0f} contacts)")
            if info[(scene, b)][2]:
                print(f"memory per ball (resident memory slope {a}-{b} balls, after the run): "
                      f"{slope(2):.0f} bytes")
            print(f"memory per ball (peak memory slope {a}-{b} balls): {slope(1):.0f} bytes")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]) if len(sys.argv) == 2 else (print(__doc__) or 2))
