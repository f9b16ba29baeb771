"""Reading a validation's results store (store.py): summary.json, history columns (SPEC 8)."""
import json
import math
import os

import numpy as np

from . import windows
from .store import read_history

NAN = float("nan")
STALE = "stale: its scene changed since it was stored (not run again yet)"


class Run:
    """One member's stored results (entry: its current store manifest entry, None: not run
    yet, or stale: stored from a scene that changed since, store.split); missing values read
    as NaN."""

    def __init__(self, store, exp, name, entry=None, stale=False):
        self.exp, self.name, self.job, self.stale = exp, name, entry or {}, stale
        self.dir = os.path.join(store, exp, name)
        self.summary = None
        try:
            if entry is not None:
                with open(os.path.join(self.dir, "summary.json")) as f:
                    self.summary = json.load(f)
        except (OSError, ValueError):
            pass
        self._hist = None
        self._window = None

    @property
    def ok(self):
        return self.summary is not None and self.summary.get("status") in ("finished", "unstable")

    @property
    def pending(self):
        """Not run yet, or stale: its results are still to come (a failed job is not pending)."""
        return self.summary is None and (self.stale or self.job.get("rc") is None)

    def get(self, *path, default=NAN):
        v = self.summary or {}
        for k in path:
            if not isinstance(v, dict) or k not in v:
                return default
            v = v[k]
        return v

    def res(self, *path):
        """A number of summary.json `results` (NaN where absent)."""
        v = self.get("results", *path)
        return float(v) if isinstance(v, (int, float)) else NAN

    @property
    def window(self):
        """s read at the window of its experiment from its comparable rows (windows.py)."""
        if self._window is None:
            self._window = windows.read(self)
        return self._window

    @property
    def s(self):
        """The member's dilation gradient at its window (NaN: not comparable or missing)."""
        return self.window.s

    @property
    def s_stored(self):
        """The engine's own fit (summary.json: second half of the |E| record), reported only."""
        return self.res("dilation_gradient", "slope")

    @property
    def coordination(self):
        """Mean coordination number of the two measurement spheres at the end (SPEC 8)."""
        lo, hi = self.res("sphere_lower", "coordination_number"), self.res("sphere_upper", "coordination_number")
        return 0.5 * (lo + hi)

    def hist(self, col):
        """A stored history column (None where absent; store.COLUMNS are stored)."""
        if self._hist is None:
            self._hist = read_history(os.path.join(self.dir, "history.csv.gz")) if self.summary else {}
        return self._hist.get(col)

    @property
    def wall_s(self):
        w = self.job.get("wall_s")
        return float(w) if w is not None else float(self.get("total_wall_time_s"))

    @property
    def balls(self):
        return int(self.get("n_particles", default=0))

    def status_text(self):
        if self.summary is None:
            if self.stale:
                return STALE
            rc = self.job.get("rc")
            return "not run yet" if rc is None else f"error (exit {rc})"
        reason = self.summary.get("stop_reason", "")
        return f"{self.summary.get('status')}: {reason[:90] + '...' if len(reason) > 90 else reason}"


def fmt(x, digits=3):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    if isinstance(x, (int, np.integer)) or (isinstance(x, float) and x.is_integer() and abs(x) < 1e6):
        return str(int(x))
    return f"{x:.{digits}g}"


def finite(values):
    return [v for v in values if v is not None and math.isfinite(v)]


def mean_sd(values):
    v = finite(values)
    if not v:
        return NAN, NAN
    return float(np.mean(v)), float(np.std(v, ddof=1)) if len(v) > 1 else NAN
