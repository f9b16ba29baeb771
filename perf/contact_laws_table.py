#!/usr/bin/env python3
"""Table of perf/contact_laws.sh: medians over repetitions of the cost per contact-update
(whole step / touching-or-bonded contacts) and the throughput, per size and law, with the
plain linear law against the engine before the bitumen laws."""
import csv
import statistics
import sys
from collections import defaultdict

rows = list(csv.DictReader(open(sys.argv[1])))
runs = defaultdict(list)
for r in rows:
    runs[(r["size"], r["member"])].append(r)
sizes = list(dict.fromkeys(r["size"] for r in rows))
members = list(dict.fromkeys(r["member"] for r in rows))
print("| law | N | contacts/ball | ns per contact-update (median, min-max) | Mpps (median) | vs linear |")
print("|---|---|---|---|---|---|")
for s in sizes:
    base = None
    for m in members:
        rs = runs.get((s, m))
        if not rs:
            continue
        ns = [float(r["ns_per_contact_update"]) for r in rs]
        pps = statistics.median(float(r["pps"]) for r in rs) / 1e6
        med = statistics.median(ns)
        if m == "linear":
            base = med
        rel = f"{med / base:.2f}x" if base else "-"
        print(f"| {m} | {rs[0]['N']} | {float(rs[0]['contacts_per_ball']):.2f} | "
              f"{med:.2f} ({min(ns):.2f}-{max(ns):.2f}) | {pps:.2f} | {rel} |")
    before = runs.get((s, "linear_before"))
    for label in ("linear", "linear_generic"):
        now = runs.get((s, label))
        if before and now:
            b = statistics.median(float(r["pps"]) for r in before)
            n = statistics.median(float(r["pps"]) for r in now)
            print(f"\nN = {now[0]['N']}: {label} now / before = {n / b:.3f} "
                  f"({n / 1e6:.2f} vs {b / 1e6:.2f} Mpps, median of {len(now)})")
    print()
