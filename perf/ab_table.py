#!/usr/bin/env python3
"""Table of perf/ab_bench.sh from its CSV.

Usage: ab_table.py results/ab/ab.csv

Per scene, size and thread count: ns per particle-step of A and B, median and minimum over
the rounds, and B's median against A's; then, where both 1 and 2 threads ran, each side's
2-thread speed-up per round (the rounds pair a side's 1- and 2-thread runs of one round).
"""
import csv
import statistics
import sys
from collections import defaultdict


def main(path):
    ns = defaultdict(dict)  # (scene, N, threads, side) -> {round: ns per particle-step}
    with open(path) as f:
        for row in csv.DictReader(f):
            key = (row["scene"], int(row["N"]), int(row["threads"]), row["side"])
            ns[key][int(row["round"])] = 1e9 / float(row["pps"])
    cases = sorted({k[:3] for k in ns})
    print("| scene | balls | threads | A: median (min) ns | B: median (min) ns | B / A (medians) |")
    print("|---|---|---|---|---|---|")
    for case in cases:
        a, b = (list(ns.get(case + (s,), {}).values()) for s in "AB")
        if not a or not b:
            continue
        ma, mb = statistics.median(a), statistics.median(b)
        print(f"| {case[0]} | {case[1]} | {case[2]} | {ma:.1f} ({min(a):.1f}) "
              f"| {mb:.1f} ({min(b):.1f}) | {mb / ma:.3f} |")
    pairs = sorted({k[:2] for k in ns if k[2] == 1} & {k[:2] for k in ns if k[2] == 2})
    if pairs:
        print("\n| scene | balls | A: 2-thread speed-up per round | B: 2-thread speed-up per round |")
        print("|---|---|---|---|")
        for scene, n in pairs:
            cells = []
            for s in "AB":
                one, two = ns.get((scene, n, 1, s), {}), ns.get((scene, n, 2, s), {})
                cells.append(" ".join(f"{one[r] / two[r]:.2f}" for r in sorted(one) if r in two))
            print(f"| {scene} | {n} | {cells[0]} | {cells[1]} |")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
