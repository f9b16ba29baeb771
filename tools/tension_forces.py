#!/usr/bin/env python3
"""Tensile contact-force distribution of a bonded specimen (SPEC 11, "Bond strength of V4"):
the study chose the V4 mean bond strength relative to the tensile contact forces of the
fully bonded V1 specimen (section 6.5). From one or more snapshots (a run with
run.snapshot_every > 0): histogram, count, mean, median, 95th percentile and range of the
tensile normal forces (normal_force < 0 in the snapshot: tension), and their share of the
bonded contacts.

Usage: tension_forces.py OUT.png SNAPSHOT.h5 [SNAPSHOT.h5 ...] [--json OUT.json] [--strength F]
(--strength: a bond strength in N to mark on the histogram and to count the forces above it)
"""
import argparse
import json
import sys

import matplotlib

matplotlib.use("Agg")
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def tension_stats(path, strength=None):
    with h5py.File(path, "r") as h5:
        fn = h5["contacts/normal_force"][()]
        bond = h5["contacts/bond"][()]
        time = float(h5.attrs["time"])
    bonded = bond == 1
    t = -fn[(fn < 0) & bonded]  # N, magnitude of the tensile force at bonded contacts
    out = {"snapshot": path, "time_s": time, "bonded_contacts": int(bonded.sum()),
           "tensile_contacts": int(t.size)}
    if t.size:
        out.update(mean_N=float(t.mean()), median_N=float(np.median(t)),
                   p95_N=float(np.percentile(t, 95)), min_N=float(t.min()), max_N=float(t.max()))
        if strength is not None:
            out["above_strength"] = int((t >= strength).sum())
    return out, t


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("out")
    p.add_argument("snapshots", nargs="+")
    p.add_argument("--json", default=None)
    p.add_argument("--strength", type=float, default=None)
    a = p.parse_args(argv)
    stats, fig = [], plt.figure(figsize=(6.5, 4.2))
    ax = fig.add_subplot()
    for path in a.snapshots:
        s, t = tension_stats(path, a.strength)
        stats.append(s)
        if t.size:
            ax.hist(t, bins=40, histtype="step", label=f"t = {s['time_s']:.3g} s (mean {s['mean_N']:.3g} N)")
    if a.strength is not None:
        ax.axvline(a.strength, color="k", ls="--", lw=1, label=f"bond strength {a.strength:g} N")
    ax.set_xlabel("tensile normal force at bonded contacts (N)")
    ax.set_ylabel("contacts")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    text = json.dumps(stats, indent=1)
    if a.json:
        with open(a.json, "w") as f:
            f.write(text + "\n")
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
