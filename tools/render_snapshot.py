#!/usr/bin/env python3
"""ParaView-free picture of one snapshot: balls as points, contacts as lines coloured by
their normal force (compression blue, tension red, as the reference study draws them),
line width proportional to |normal force|.

Usage: render_snapshot.py SNAPSHOT.h5 OUT.png [--title TEXT]
(snapshots are DIR/snapshots/snap_NNNNNN.h5 of a run with run.snapshot_every > 0)
"""
import argparse
import sys

import matplotlib

matplotlib.use("Agg")
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Line3DCollection  # noqa: E402


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("snapshot")
    parser.add_argument("out")
    parser.add_argument("--title", default=None)
    args = parser.parse_args(argv)
    with h5py.File(args.snapshot, "r") as h5:
        x = h5["balls/position"][()] * 1e3  # mm
        r = h5["balls/radius"][()] * 1e3
        link = h5["contacts/connectivity"][()]
        fn = h5["contacts/normal_force"][()]
        time = float(h5.attrs["time"])
    fig = plt.figure(figsize=(6, 7))
    ax = fig.add_subplot(projection="3d")
    ax.scatter(x[:, 0], x[:, 1], x[:, 2], s=(r / r.max()) ** 2 * 12, c="0.75", alpha=0.35,
               depthshade=False)
    if len(link):
        segs = np.stack([x[link[:, 0]], x[link[:, 1]]], axis=1)
        scale = np.abs(fn).max() or 1.0
        colours = np.where(fn >= 0, "tab:blue", "tab:red")
        ax.add_collection(Line3DCollection(segs, colors=colours,
                                           linewidths=0.3 + 3.0 * np.abs(fn) / scale))
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_zlabel("z (mm)")
    span = (x.max(axis=0) - x.min(axis=0)).max() / 2
    mid = (x.max(axis=0) + x.min(axis=0)) / 2
    for setter, m in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), mid):
        setter(m - span, m + span)
    n_t = int((fn < 0).sum())
    ax.set_title(args.title or f"t = {time:.3g} s: {len(fn)} contacts "
                 f"(blue compression, red tension: {n_t})")
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
