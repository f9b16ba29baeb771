#!/usr/bin/env python3
"""Error against speed-up of a trade-off study (`dem tradeoff`).

Usage: dem_tradeoff_plot.py TRADEOFF_DIR   (`dem tradeoff` calls this at the end)

Writes TRADEOFF_DIR/tradeoff.png: for each member but the reference, the relative L2 and
largest errors of the axial strain against time (and of the radial strain where measured)
against its speed-up over the reference, log-log, each point labelled with its value.
Members with no error (the reference, or one that did not overlap) are left out.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SERIES = [
    ("axial_strain_rel_l2", "axial strain, relative L2", "o-"),
    ("axial_strain_rel_max", "axial strain, largest", "s--"),
    ("radial_strain_rel_l2", "radial strain, relative L2", "^:"),
]


def number(text):
    try:
        return float(text)
    except ValueError:
        return None


def main(argv):
    if len(argv) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    table = os.path.join(argv[0], "tradeoff.csv")
    if not os.path.isfile(table):
        print(f"dem tradeoff plot: no tradeoff.csv in '{argv[0]}'", file=sys.stderr)
        return 2
    with open(table) as f:
        rows = list(csv.DictReader(f))
    key = list(rows[0].keys())[1] if rows else "value"
    fig, ax = plt.subplots(figsize=(6, 4.2))
    drawn = 0
    for column, label, style in SERIES:
        pts = []
        for row in rows:
            x, y = number(row["speed_up"]), number(row[column])
            if row["reference"] == "1" or x is None or y is None or y <= 0:
                continue
            pts.append((x, 100 * y, row[key]))
        if not pts:
            continue
        pts.sort()
        ax.plot([p[0] for p in pts], [p[1] for p in pts], style, label=label)
        if column == "axial_strain_rel_l2":
            for x, y, v in pts:
                ax.annotate(v, (x, y), textcoords="offset points", xytext=(4, 4), fontsize=7)
        drawn += 1
    ref = next((r[key] for r in rows if r["reference"] == "1"), "?")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(f"speed-up over the reference ({key} = {ref})")
    ax.set_ylabel("error against the reference (%)")
    ax.set_title(f"dem tradeoff: {key}", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    if drawn:
        ax.legend(fontsize=8)
    fig.tight_layout()
    out = os.path.join(argv[0], "tradeoff.png")
    fig.savefig(out, dpi=110)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
