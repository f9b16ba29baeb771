"""Report building blocks: sections, tables, verdicts and the rules they are decided by.

Every verdict is computed from measured numbers by a rule stated in its own text (issue 8);
`holds` is True, False, NC (a judged member is not comparable: rules.py) or None when the
runs it needs are missing. The rules and their thresholds: rules.py.
"""
import math

import numpy as np

from .data import NAN, finite, fmt, mean_sd
from .rules import RULES
from .windows import Pending

NC = "not comparable"

# SPEC 10 behaviours (and the SPEC 8 mean-field remark), each judged by one or more verdicts.
BEHAVIOURS = {
    "K1": "Equal compressive and tensile normal stiffness gives contraction under compression",
    "K2": "Raising Kc/Kt makes the sample dilate",
    "K3": "The dilation gradient levels off at high Kc/Kt ratios",
    "K4": "Lower shear stiffness gives more dilation",
    "P1": "Poisson's ratio depends only on Ks/Kn",
    "P2": "The bulk modulus is linear in Kn and almost independent of Ks",
    "P3": "Moduli converge once the sample has several thousand balls",
    "B1": "Burgers creep curves show an instantaneous, a delayed elastic and a steady viscous part",
    "D1": "In uniaxial creep the dilation gradient does not depend on the deviator stress",
    "D2": "In triaxial creep the dilation gradient falls as the stress ratio rises",
    "D3": "The coordination number rises with confinement",
    "R1": "Removing bonds increases dilation",
    "R2": "Raising friction at the unbonded contacts increases dilation",
    "C1": "Clumps raise the coordination number",
    "C2": "Clumps raise the dilation once few bonds remain",
    "S1": "Density scaling leaves the creep response essentially unchanged after the initial "
          "transient while cutting run time by orders of magnitude",
    "M1": "Measured bulk modulus slightly below the mean-field line (SPEC 8, Eq. 5.15)",
    "D4": "In triaxial creep at a fixed stress ratio the dilation gradient does not depend on the "
          "deviator stress (T2; issue 32)",
    "P4": "Bonds break progressively before failure (V4, section 6.5; issue 32)",
}


class Section:
    def __init__(self, exp_id, title):
        self.id, self.title = exp_id, title
        self.lines, self.verdicts = [], []

    def text(self, s):
        self.lines.append(s)
        self.lines.append("")

    def fig(self, path, caption):
        if path:
            self.lines.append(f"![{caption}]({path})")
            self.lines.append("")
        else:
            self.text(f"*(no figure: {caption}: no data)*")

    def table(self, header, rows):
        if not rows:
            self.text("*(no runs)*")
            return
        self.lines.append("| " + " | ".join(cell(h) for h in header) + " |")
        self.lines.append("|" + "---|" * len(header))
        for r in rows:
            self.lines.append("| " + " | ".join(cell(c if isinstance(c, str) else fmt(c)) for c in r) + " |")
        self.lines.append("")

    def verdict(self, rule_id, holds, numbers, need=None, nc=None):
        """rule_id: a rules.RULES key; numbers: the measured numbers that decide it; need: the
        numbers it judges (undecided with fewer than two of them measured: missing ones, e.g. a
        run that stopped before its fit, are left out of the rule); nc: why judged members are
        not comparable (any -> the verdict is NC, never holds), and the judged members still to
        run (windows.Pending: undecided until they have run)."""
        rule = RULES[rule_id]
        pending = [x for x in nc or () if isinstance(x, Pending)]
        nc = [x for x in nc or () if not isinstance(x, Pending)]
        if need is not None and len([x for x in need if usable(x)]) < 2:
            holds = None
        if nc:
            holds = NC
            numbers += "; not comparable: " + "; ".join(nc)
        if pending:
            holds = None
            numbers += "; waiting for " + ", ".join(pending)
        text = f"{numbers} (rule {rule_id}: {rule.sentence()})"
        self.verdicts.append((rule.behaviour, holds if holds in (None, NC) else bool(holds), text, rule_id))

    def markdown(self):
        out = list(self.lines)
        if self.verdicts:
            out.append("Verdicts (SPEC 10):")
            out.append("")
            for key, holds, rule, _ in self.verdicts:
                out.append(f"- {word(holds)} - {key} {BEHAVIOURS[key]}: {rule}")
            out.append("")
        return out


def s_cells(r):
    """s at the member's window, the |E| range it was read over, and how (windows.py)."""
    if not r.ok:
        return ["-", "-", "-"]
    w = r.window
    rng = "-" if not usable(w.lo, w.hi) else (f"{100 * w.lo:.2f} %" if w.lo == w.hi
                                               else f"{100 * w.lo:.2f}-{100 * w.hi:.2f} %")
    if w.nc:
        return [f"not used ({fmt(w.s_read)})", rng, f"not comparable: {w.nc}"]
    return [fmt(w.s), rng, w.flag + (f"; rows cut: {w.cut}" if w.cut else "")]


def cell(text):
    """Text for a markdown table cell: its pipes (|E|, |axial strain|) escaped."""
    return text.replace("|", "\\|")


def word(holds):
    if holds == NC:
        return "**not comparable**"
    return {True: "**holds**", False: "**does not hold**"}.get(holds, "**undecided** (numbers missing)")


# --- rules -----------------------------------------------------------------------------

def usable(*values):
    return all(v is not None and math.isfinite(v) for v in values)


def spearman(x, y):
    """Rank correlation of the finite pairs (NaN with fewer than 3)."""
    pairs = [(a, b) for a, b in zip(x, y) if usable(a, b)]
    if len(pairs) < 3:
        return NAN
    rx = np.argsort(np.argsort([p[0] for p in pairs]))
    ry = np.argsort(np.argsort([p[1] for p in pairs]))
    if np.std(rx) == 0 or np.std(ry) == 0:
        return NAN
    return float(np.corrcoef(rx, ry)[0, 1])


def monotone(values, increasing=True):
    v = finite(values)
    if len(v) < 2 or len(v) != len(values):
        return None
    d = np.diff(v)
    return bool(np.all(d > 0) if increasing else np.all(d < 0))


def nums(values, digits=3):
    return ", ".join(fmt(v, digits) for v in values)


def line_fit(x, y):
    """Least-squares slope and intercept of finite pairs (NaN, NaN with fewer than 2)."""
    pairs = [(a, b) for a, b in zip(x, y) if usable(a, b)]
    if len(pairs) < 2:
        return NAN, NAN
    a, b = np.polyfit([p[0] for p in pairs], [p[1] for p in pairs], 1)
    return float(a), float(b)


def rate(t, e, t0, t1):
    """Slope of |e| against t over [t0, t1] (NaN with fewer than 2 records)."""
    keep = (t >= t0) & (t <= t1)
    if keep.sum() < 2:
        return NAN
    return float(np.polyfit(t[keep], np.abs(e[keep]), 1)[0])


def ensemble_rows(groups, metrics):
    """groups: {label: [Run]}; metrics: [(name, f(run))]. Rows: label, seeds, then
    'mean +- sd (min..max)' of each metric over the runs that finished."""
    rows = []
    for label, runs in groups.items():
        done = [r for r in runs if r.ok]
        row = [label, str(len(done))]
        for _, f in metrics:
            vals = finite([f(r) for r in done])
            mu, sd = mean_sd(vals)
            row.append(f"{fmt(mu)} +- {fmt(sd, 2)} ({fmt(min(vals))}..{fmt(max(vals))})" if vals else "-")
        rows.append(row)
    return rows
