#!/usr/bin/env python3
"""PNG figures of one run directory (history.h5 and summary.json of `dem run`).

Usage: dem_plot.py RUN_DIR [--out DIR]   (`dem plot RUN_DIR` calls this)

Writes to DIR (default RUN_DIR/plots) every figure the run's records allow:
  axial_strain_vs_time.png          |axial strain| against time
  radial_vs_axial_strain.png        radial against axial strain
  volumetric_vs_distortional.png    H against |E| with the fitted dilation gradient (SPEC 8)
  stress_vs_strain.png              top platen stress against |axial strain| with the fitted E
  coordination_porosity.png         coordination number and sphere porosity against strain
  broken_bonds_vs_strain.png        broken bonds against |axial strain|
Strains are in percent, extension positive as in SPEC 8 (Eq. 5.18).
"""
import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def column(h5, name):
    return h5[name][()] if name in h5 else None


def axes(title, xlabel, ylabel):
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.set_title(title)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    return fig, ax


def save(fig, out, name, made):
    path = os.path.join(out, name)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    made.append(path)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir")
    parser.add_argument("--out", default=None)
    args = parser.parse_args(argv)
    history = os.path.join(args.run_dir, "history.h5")
    if not os.path.isfile(history):
        print(f"dem plot: no history.h5 in '{args.run_dir}' (expected a `dem run` output)", file=sys.stderr)
        return 2
    summary = {}
    summary_path = os.path.join(args.run_dir, "summary.json")
    if os.path.isfile(summary_path):
        with open(summary_path) as f:
            summary = json.load(f)
    results = summary.get("results", {})
    name = summary.get("run_name", os.path.basename(os.path.normpath(args.run_dir)))
    out = args.out or os.path.join(args.run_dir, "plots")
    os.makedirs(out, exist_ok=True)
    made, skipped = [], []
    with h5py.File(history, "r") as h5:
        t = column(h5, "time")
        e33 = column(h5, "axial_strain")
        e11 = column(h5, "radial_strain")
        H = column(h5, "volumetric_strain")
        E = column(h5, "distortional_strain")
        z = column(h5, "coordination_number")
        n_lo = column(h5, "spheres/lower/porosity")
        n_hi = column(h5, "spheres/upper/porosity")
        s_top = column(h5, "walls/top/stress")
        broken = column(h5, "bonds/broken")
    if t is None or len(t) == 0:
        print("dem plot: history.h5 has no rows", file=sys.stderr)
        return 2
    t_rel = t - t[0]
    if e33 is not None:
        fig, ax = axes(f"{name}: axial strain", "time in the main stage (s)", "|axial strain| (%)")
        ax.plot(t_rel, 100 * np.abs(e33))
        save(fig, out, "axial_strain_vs_time.png", made)
    else:
        skipped.append("axial_strain_vs_time (no axial strain)")
    if e33 is not None and e11 is not None:
        fig, ax = axes(f"{name}: radial against axial strain", "axial strain e33 (%)",
                       "radial strain e11 (%)")
        ax.plot(100 * e33, 100 * e11)
        save(fig, out, "radial_vs_axial_strain.png", made)
    else:
        skipped.append("radial_vs_axial_strain (no radial gauges)")
    if H is not None and E is not None:
        fig, ax = axes(f"{name}: dilation (H > 0) and contraction",
                       "|distortional strain E| (%)", "volumetric strain H (%)")
        ax.plot(100 * np.abs(E), 100 * H, label="DEM")
        fit = results.get("dilation_gradient")
        if fit:
            lo, hi = fit["abs_E_window"]
            x = np.linspace(lo, hi, 20)
            ax.plot(100 * x, 100 * (fit["intercept"] + fit["slope"] * x), "--",
                    label=f"fit s = dH/d|E| = {fit['slope']:.3g}")
        ax.axhline(0, color="k", lw=0.5)
        ax.legend()
        save(fig, out, "volumetric_vs_distortional.png", made)
    else:
        skipped.append("volumetric_vs_distortional (no strain gauges)")
    if s_top is not None and e33 is not None:
        fig, ax = axes(f"{name}: stress against strain", "|axial strain| (%)", "axial stress (MPa)")
        ax.plot(100 * np.abs(e33), s_top / 1e6, label="top platen")
        mod = results.get("moduli")
        if mod:
            sf = mod["stress_fit"]
            x = np.linspace(0, np.max(np.abs(e33)), 20)
            ax.plot(100 * x, (sf["intercept"] + mod["young_Pa"] * x) / 1e6, "--",
                    label=f"fit E = {mod['young_Pa'] / 1e9:.3g} GPa")
        ax.legend()
        save(fig, out, "stress_vs_strain.png", made)
    else:
        skipped.append("stress_vs_strain (no top platen)")
    strain_axis = 100 * np.abs(e33) if e33 is not None else t_rel
    strain_label = "|axial strain| (%)" if e33 is not None else "time in the main stage (s)"
    if z is not None:
        fig, ax = axes(f"{name}: coordination and porosity", strain_label, "coordination number (-)")
        ax.plot(strain_axis, z, color="C0", label="coordination number")
        if n_lo is not None and n_hi is not None:
            ax2 = ax.twinx()
            ax2.plot(strain_axis, 0.5 * (n_lo + n_hi), color="C1", label="porosity")
            ax2.set_ylabel("porosity of the spheres (-)", color="C1")
        save(fig, out, "coordination_porosity.png", made)
    if broken is not None and np.any(broken > 0):
        fig, ax = axes(f"{name}: bond breakage", strain_label, "broken bonds (-)")
        ax.plot(strain_axis, broken)
        save(fig, out, "broken_bonds_vs_strain.png", made)
    else:
        skipped.append("broken_bonds_vs_strain (no broken bonds)")
    for path in made:
        print(path)
    for s in skipped:
        print(f"skipped: {s}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
