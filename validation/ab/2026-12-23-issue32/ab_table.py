#!/usr/bin/env python3
"""A/B table of run directories (issue 32 diagnosis): per run the stop, |E| reached, and s read
at the F1 window (|E| 6-8 %) and the steady window, with the comparability flags of
tools/validation/windows.py. Usage: ab_table.py RUNS_DIR [names...]"""
import json
import os
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "tools"))
from validation import windows  # noqa: E402


class DirRun:
    """A run directory seen as tools/validation's Run (summary.json + history.h5)."""

    def __init__(self, d):
        self.dir, self.name, self.exp = d, os.path.basename(d), "F1"
        with open(os.path.join(d, "summary.json")) as f:
            self.summary = json.load(f)
        self.h = {}
        with h5py.File(os.path.join(d, "history.h5"), "r") as h5:
            h5.visititems(lambda k, v: self.h.__setitem__(k, v[()]) if isinstance(v, h5py.Dataset) else None)

    ok = property(lambda self: self.summary.get("status") in ("finished", "unstable"))

    def get(self, *path, default=float("nan")):
        v = self.summary
        for k in path:
            if not isinstance(v, dict) or k not in v:
                return default
            v = v[k]
        return v

    def hist(self, col):
        v = self.h.get(col)
        return None if v is None else np.asarray(v, float)


def main(argv):
    root = argv[0]
    names = argv[1:] or sorted(n for n in os.listdir(root) if os.path.isdir(os.path.join(root, n)))
    print("| run | stop | simulated (s) | \\|E\\| reached | broken bonds | s at \\|E\\| 6-8 % | steady s | not comparable because |")
    print("|---|---|---|---|---|---|---|---|")
    for n in names:
        if not os.path.exists(os.path.join(root, n, "summary.json")):
            continue
        r = DirRun(os.path.join(root, n))
        E = np.abs(r.hist("distortional_strain"))
        w = windows.read(r, "F1")
        st = windows.read(r, "V1")
        stop = r.get("stop_reason", default="")
        stop = "collapse" if windows.COLLAPSE in stop else ("failure rate" if windows.FAILURE_RATE in stop else stop[:40])
        f = lambda x: "-" if x is None or not np.isfinite(x) else f"{x:.3g}"  # noqa: E731
        print(f"| {n} | {stop} | {r.get('simulated_time_s'):.3g} | {100 * E.max():.2f} % | "
              f"{f(r.get('results', 'bonds_broken'))} | {f(w.s_read)} | {f(st.s_read)} | {w.nc or st.nc or ''} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
