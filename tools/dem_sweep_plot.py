#!/usr/bin/env python3
"""Overlay figures of a sweep directory (`dem sweep`): every member in one figure.

Usage: dem_sweep_plot.py SWEEP_DIR   (`dem sweep` calls this at the end)

Writes SWEEP_DIR/plots/: axial_strain_vs_time.png (|axial strain| against time),
volumetric_vs_distortional.png (H against |E|), stress_vs_strain.png (top platen stress
against |axial strain|), one line per member labelled with its varied values.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

FIGURES = [
    ("axial_strain_vs_time.png", "time", "axial_strain", "time in the main stage (s)",
     "|axial strain| (%)"),
    ("volumetric_vs_distortional.png", "distortional_strain", "volumetric_strain",
     "|distortional strain E| (%)", "volumetric strain H (%)"),
    ("stress_vs_strain.png", "axial_strain", "walls/top/stress", "|axial strain| (%)",
     "top platen stress (MPa)"),
]


def main(argv):
    if len(argv) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    sweep = argv[0]
    table = os.path.join(sweep, "sweep.csv")
    if not os.path.isfile(table):
        print(f"dem sweep plot: no sweep.csv in '{sweep}'", file=sys.stderr)
        return 2
    with open(table) as f:
        rows = list(csv.DictReader(f))
    keys = [k for k in rows[0].keys() if "." in k] if rows else []
    out = os.path.join(sweep, "plots")
    os.makedirs(out, exist_ok=True)
    for name, xcol, ycol, xlabel, ylabel in FIGURES:
        fig, ax = plt.subplots(figsize=(6, 4))
        drawn = 0
        for row in rows:
            path = os.path.join(sweep, row["member"], "history.h5")
            if not os.path.isfile(path):
                continue
            with h5py.File(path, "r") as h5:
                if xcol not in h5 or ycol not in h5:
                    continue
                x, y = h5[xcol][()], h5[ycol][()]
            if xcol == "time":
                x = x - x[0]
            else:
                x = 100 * np.abs(x)
            y = y / 1e6 if ycol.endswith("stress") else 100 * (np.abs(y) if ycol == "axial_strain" else y)
            ax.plot(x, y, label=", ".join(f"{k.split('.')[-1]}={row[k]}" for k in keys))
            drawn += 1
        if drawn:
            ax.set_xlabel(xlabel)
            ax.set_ylabel(ylabel)
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=7)
            fig.tight_layout()
            fig.savefig(os.path.join(out, name), dpi=110)
            print(os.path.join(out, name))
        plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
