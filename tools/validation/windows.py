"""Where a member's dilation gradient s is read, and which of its history rows may be read
(SPEC 8 Eq. 6.2, SPEC 11; issue 32, item 2). The windows themselves are rules.WINDOWS.

Comparable rows: a run's history rows less
- a collapse: a run that stopped at the platen-collapse stop ("the specimen collapsed") is a
  collapse the study's specimens do not have: the member is not comparable;
- rows where every radial gauge lost contact: from the first row (after the first) where the
  column `radial_gauges_in_contact` reads 0, or where the radial strain reads exactly 0 again
  after non-zero rows (a gauge-less radial strain);
- a terminal burst: the last row intervals, after the first 10 % of the rows, whose strain
  rate (the larger of |de33/dt| and |de11/dt|) each exceed BURST_FACTOR x the steady rate
  (the median rate of the intervals after the first 10 %), up to the end: a single spike
  mid-record (one gauge ball's jump) is not a burst;
  a run that stopped at a failure-rate stop loses at least its last row (the one that
  tripped the stop).
A member whose comparable rows do not reach its window is not comparable ("ends at |E| = x %")
and its s is never used by a rule.
"""
import numpy as np

from .rules import WINDOWS, window_of

LOCAL_WIDTH = 0.005      # local s(|E|): rows within +- LOCAL_WIDTH / 2 of |E| at the centre row,
LOCAL_MIN_ROWS = 5       # or the LOCAL_MIN_ROWS rows centred on it where fewer (coarse records)
STEADY_MIN_SPAN = 0.001  # "H stays > 0": over at least LOCAL_MIN_ROWS rows and 0.1 % of |E|
WINDOW_MIN_ROWS = 3      # a fixed |E| window needs at least this many comparable rows in it
BURST_FACTOR = 10.0      # terminal burst: rate above this x the steady (median) rate
SKIP_FRAC = 0.10         # the loading step: the first 10 % of the rows are not searched for a burst
COLLAPSE = "the specimen collapsed"          # src/protocol/compress.cpp, platen-collapse stop
FAILURE_RATE = "failure: axial strain rate"  # src/protocol/compress.cpp, failure-rate stops
GAUGES = "radial_gauges_in_contact"          # history column: gauges with at least one contact


class Reading:
    """s of one member at its window: s (NaN where not comparable or missing), the |E| range
    used (lo, hi), flag (how it was read), nc (why not comparable, None: comparable), n (the
    comparable rows), rows (the rows the window used), at (V7: |E| of the largest local s)."""

    def __init__(self, s=float("nan"), lo=float("nan"), hi=float("nan"), flag="", nc=None, n=0, rows=None,
                 at=float("nan"), cut=""):
        self.s, self.lo, self.hi, self.flag, self.nc, self.n, self.at, self.cut = s, lo, hi, flag, nc, n, at, cut
        self.rows = rows if rows is not None else slice(0, 0)
        self.member = None   # the member-level reason (a collapse), None: none


def comparable_rows(run):
    """(number of comparable rows, why rows were cut ("" none), member-level reason or None)."""
    t, e33, e11 = run.hist("time"), run.hist("axial_strain"), run.hist("radial_strain")
    if t is None or e33 is None or len(t) == 0:
        return 0, "", None
    n, why = len(t), []
    reason = run.get("stop_reason", default="") or ""
    gauges = run.hist(GAUGES)
    if gauges is not None:
        off = np.nonzero(gauges[1:n] <= 0)[0]
        if len(off):
            n, why = off[0] + 1, why + [f"every radial gauge out of contact from t = {t[off[0] + 1]:.4g} s"]
    if e11 is not None:
        nz = np.nonzero(e11[:n] != 0)[0]
        if len(nz):
            zero = np.nonzero(e11[nz[0]:n] == 0)[0]
            if len(zero):
                n, why = nz[0] + zero[0], why + [f"radial strain back to 0 (gauges out of contact) from t = "
                                                 f"{t[nz[0] + zero[0]]:.4g} s"]
    if FAILURE_RATE in reason and n == len(t):
        n, why = n - 1, why + ["the row of the failure-rate stop"]
    b = burst_start(t[:n], e33[:n], e11[:n] if e11 is not None else None)
    if b is not None:
        n, why = b, why + [f"terminal burst from t = {t[b]:.4g} s (strain rate > {BURST_FACTOR:g} x steady)"]
    member = None
    if COLLAPSE in reason:
        member = "collapsed (" + reason.split("(")[1].split(")")[0] + ")" if "(" in reason else "collapsed"
    return n, "; ".join(why), member


def rates(t, e33, e11):
    dt = np.diff(t)
    r = np.abs(np.diff(e33))
    if e11 is not None:
        r = np.maximum(r, np.abs(np.diff(e11)))
    return np.where(dt > 0, r / np.where(dt > 0, dt, 1), 0.0)


def burst_start(t, e33, e11):
    """Rows before a terminal burst (None: no burst), see the module text."""
    if len(t) < 10:
        return None
    r = rates(t, e33, e11)
    k = max(1, int(SKIP_FRAC * len(t)))
    steady = np.median(r[k:])
    if steady <= 0:
        return None
    cold = np.nonzero(r[k:] <= BURST_FACTOR * steady)[0]   # interval i joins rows i and i + 1
    last_cold = k + cold[-1] if len(cold) else k - 1
    return int(last_cold) + 2 if last_cold + 1 < len(r) else None   # rows up to the burst's first


def slope(x, y):
    if len(x) < 2 or np.ptp(x) <= 0:
        return float("nan")
    return float(np.polyfit(x, y, 1)[0])


def local_s(E, H):
    """(|E| of each centre row, local s): least-squares slope of H on |E| over the rows within
    LOCAL_WIDTH of |E| around it, or the LOCAL_MIN_ROWS rows centred on it where fewer rows are
    that close; only centre rows whose whole window lies inside the record (no one-sided
    window at its ends)."""
    mid, s = [], []
    if len(E) == 0:
        return np.array(mid), np.array(s)
    lo, hi, h = E.min() + LOCAL_WIDTH / 2, E.max() - LOCAL_WIDTH / 2, LOCAL_MIN_ROWS // 2
    for i in range(len(E)):
        keep = np.abs(E - E[i]) <= LOCAL_WIDTH / 2
        if keep.sum() < LOCAL_MIN_ROWS:
            if i < h or i + h >= len(E):
                continue
            keep = np.zeros(len(E), bool)
            keep[i - h:i + h + 1] = True
        elif not lo <= E[i] <= hi:
            continue
        if np.ptp(E[keep]) > 0:
            mid.append(E[i])
            s.append(slope(E[keep], H[keep]))
    return np.array(mid), np.array(s)


def positive_from(E, H):
    """First row after which H stays > 0 (None: H never turns positive for LOCAL_MIN_ROWS rows
    spanning STEADY_MIN_SPAN of |E|)."""
    neg = np.nonzero(H <= 0)[0]
    k = 0 if len(neg) == 0 else neg[-1] + 1
    return k if len(H) - k >= LOCAL_MIN_ROWS and np.ptp(E[k:]) >= STEADY_MIN_SPAN else None


def read(run, exp=None):
    """The Reading of one member at its experiment's window (rules.EXPERIMENT_WINDOW)."""
    win = window_of(exp or run.exp)
    if not run.ok:
        return finish(Reading())
    n, cut, member = comparable_rows(run)
    Hc, Ec = run.hist("volumetric_strain"), run.hist("distortional_strain")
    if Hc is None or Ec is None or n < 2:
        out = Reading(nc=member, n=n, cut=cut)
        out.member = member
        return finish(out)
    E, H = np.abs(Ec[:n]), Hc[:n]
    end = float(E.max()) if n else 0.0
    out = Reading(n=n, cut=cut, nc=member)
    out.member = member
    w = WINDOWS[win]
    if win == "E6-8" or (win == "to4" and end < w["hi"]):
        if end < w["hi"] and out.nc is None:
            out.nc = f"ends at |E| = {100 * end:.2f} %" + (f" ({cut})" if cut else "")
        if win == "E6-8":
            idx = np.nonzero((E >= w["lo"]) & (E <= w["hi"]))[0]
            out.lo, out.hi, out.flag = w["lo"], w["hi"], "|E| 6-8 %"
            if len(idx) >= WINDOW_MIN_ROWS:
                out.rows = slice(idx[0], idx[-1] + 1)
                out.s = slope(E[idx], H[idx])
            elif out.nc is None:
                out.nc = f"{len(idx)} comparable rows in the window (at least {WINDOW_MIN_ROWS} needed)"
            return finish(out)
    if win == "peak":
        mid, s = local_s(E, H)
        if len(s):
            i = int(np.nanargmax(s))
            out.s, out.at, out.lo, out.hi = float(s[i]), float(mid[i]), float(mid[i]), float(mid[i])
            out.flag = f"largest local s, at |E| = {100 * mid[i]:.2f} %"
            out.rows = slice(0, n)
        elif out.nc is None:
            out.nc = "too few rows for a local s"
        return finish(out)
    top = n if win != "to4" else int(np.searchsorted(np.maximum.accumulate(E), w["hi"], side="right"))
    k = positive_from(E[:top], H[:top])
    if k is None:   # contraction: the second half of the comparable |E| range
        half = 0.5 * (E[:top].min() + E[:top].max())
        idx = np.nonzero(E[:top] >= half)[0]
        out.flag = "H never > 0: second half of the |E| range (contraction)"
        k = idx[0] if len(idx) else 0
    else:
        out.flag = "from H > 0" + (" to |E| = 4 %" if win == "to4" else " to the end")
    out.rows = slice(k, top)
    out.s = slope(E[k:top], H[k:top])
    out.lo, out.hi = (float(E[k:top].min()), float(E[k:top].max())) if top > k else (float("nan"),) * 2
    if win == "none":
        out.flag = "elastic record, not a rule quantity; " + out.flag
    return finish(out)


def finish(out):
    if out.nc is not None:
        out.s_read, out.s = out.s, float("nan")
    else:
        out.s_read = out.s
    return out


FIGURE_MAX_E = 0.15     # the local-s figures stop at |E| = 15 % (every window lies below 8 %)


def local_curve(run):
    """(|E| in %, local s) of a member's comparable rows up to FIGURE_MAX_E, for the figures."""
    w, E, H = run.window, run.hist("distortional_strain"), run.hist("volumetric_strain")
    if E is None or H is None or w.n < 2:
        return np.zeros(0), np.zeros(0)
    mid, s = local_s(np.abs(E[:w.n]), H[:w.n])
    keep = mid <= FIGURE_MAX_E
    return 100 * mid[keep], s[keep]


def contraction(reading):
    return reading.flag.startswith("H never")


class Pending(str):
    """'member: not run yet' in not_comparable's list: the verdict waits for it (undecided),
    as a partial study has not decided what the rule judges."""


def not_comparable(runs, need_positive_h=False, s=True):
    """'member: why' for each judged member whose value is not the study's quantity (s=False:
    a rule that reads no s, e.g. a coordination number: only a collapse counts), and a Pending
    entry for each judged member still to run (not run yet, or stale)."""
    out = []
    for r in runs:
        if r is not None and r.pending:
            out.append(Pending(f"{r.name}: {'stale' if r.stale else 'not run yet'}"))
        if r is None or not r.ok:
            continue
        w = r.window
        if not s:
            if getattr(w, "member", None):
                out.append(f"{r.name}: {w.member}")
        elif w.nc:
            out.append(f"{r.name}: {w.nc}")
        elif need_positive_h and contraction(w):
            out.append(f"{r.name}: H never > 0 (the rule reads s where H > 0)")
    return out
