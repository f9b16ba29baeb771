"""Self-test cases of the windows (windows.py) and the rules (rules.py): synthetic members with
known answers, so that a window read in the wrong place or a threshold moved makes a case
fail (selftest.py runs them; no figures are drawn).

Each history is built from |E|(t) and H(|E|) (SPEC 8: e11 = (H - 1.5 E) / 3, e33 = e11 + 1.5 E
with E = -|E| in compression), so the dilation gradient of every stretch is known exactly.
"""
import numpy as np

from . import sec_creep, sec_elastic, sec_triaxial
from .core import NC
from .data import Run


def strains(E_abs, H):
    E = -np.asarray(E_abs, float)
    e11 = (np.asarray(H, float) - 1.5 * E) / 3
    return e11 + 1.5 * E, e11, E


def piecewise(E, knots):
    """H(|E|) continuous and piecewise linear: knots [(E_start, slope)], H(0) = 0."""
    H = np.zeros_like(E)
    for i, (e0, s) in enumerate(knots):
        e1 = knots[i + 1][0] if i + 1 < len(knots) else np.inf
        H += s * (np.clip(E, e0, e1) - e0)
    return H


def history(E_end, knots, n=200, t_end=20.0, h0=-0.002):
    """Columns of a creep member: |E| rising (instantaneous step, delayed, steady) to E_end,
    H = h0 * min(1, |E| / 0.5 %) + piecewise(knots)."""
    t = np.linspace(0, t_end, n)
    shape = 0.1 + 0.2 * (1 - np.exp(-t / (0.1 * t_end))) + 0.7 * t / t_end
    shape[0] = 0.0
    E = E_end * shape
    H = h0 * np.minimum(1, E / 0.005) + piecewise(E, knots)
    e33, e11, Es = strains(E, H)
    return {"time": t, "axial_strain": e33, "radial_strain": e11, "volumetric_strain": H,
            "distortional_strain": Es, "bonds/broken": 0 * t, "coordination_number": 5 + 0 * t}


class Figs:
    """Figures that draw nothing (the cases judge numbers only)."""

    def curves(self, *a, **k):
        return "case.png"

    def series(self, *a, **k):
        return "case.png"


class Ctx:
    def __init__(self, runs):
        self._runs, self.figs, self.done = runs, Figs(), {}

    def runs(self, exp):
        return self._runs.get(exp, [])

    def member(self, exp, name):
        return next((r for r in self.runs(exp) if r.name == name), None)

    def first(self, exp):
        return next(iter(self.runs(exp)), None)

    def progress(self, exp):
        return len(self.runs(exp)), len(self.runs(exp))


def member(exp, name, cols, stop="run.time = 20 s reached", **summary):
    r = Run("/nonexistent", exp, name, None)
    r.summary = {"status": "finished", "stop_reason": stop, "n_particles": 1000, "simulated_time_s": 20.0,
                 "wall_time_s": 10.0, "results": {}, **summary}
    r._hist = cols
    return r


def verdicts(sec, rule_id):
    return [h for _, h, _, rid in sec.verdicts if rid == rule_id]


WORD = {True: "holds", False: "does not hold", NC: "not comparable", None: "undecided"}


def expect(fails, case, sec, rule_id, want):
    got = [WORD[h] for h in verdicts(sec, rule_id)]
    if got != want:
        fails.append(f"case {case}: {rule_id} gave {got}, expected {want}")


def window_cases():
    """windows.py: s at each window from histories with a different slope elsewhere."""
    fails = []

    def near(case, got, want, tol=1e-3):
        if not (np.isfinite(got) and abs(got - want) <= tol):
            fails.append(f"window case {case}: s = {got}, expected {want}")

    # F1 (|E| 6-8 %): slope 0.5 inside the window, 2.0 below and -1.0 above it.
    r = member("F1", "f1_case", history(0.10, [(0.0, 2.0), (0.06, 0.5), (0.08, -1.0)]))
    near("6-8 %", r.s, 0.5)
    # Steady (V1 etc.): H falls to |E| = 1 %, then rises at 0.7 and turns positive at 1.43 %.
    r = member("V1", "v1_case", history(0.05, [(0.0, -0.3), (0.01, 0.7)], h0=0.0))
    near("steady", r.s, 0.7)
    onset = 0.01 + 0.003 / 0.7   # H = 0 there: the window starts at the first row after it
    if r.window.flag.startswith("H never") or not onset <= r.window.lo <= onset + 0.001:
        fails.append(f"window case steady: {r.window.flag} from |E| = {r.window.lo}, expected {onset}")
    # Never positive: second half of the |E| range, flagged.
    r = member("V1", "v1_contraction", history(0.02, [(0.0, -0.5), (0.01, -0.1)], h0=0.0))
    near("contraction", r.s, -0.1)
    if not r.window.flag.startswith("H never"):
        fails.append("window case contraction: not flagged")
    # V8 (to |E| = 4 %): slope 1.2 up to 4 %, 3.0 beyond (a burst the study does not read).
    r = member("V8", "v8_case", history(0.06, [(0.0, 1.2), (0.04, 3.0)], h0=0.0))
    near("to 4 %", r.s, 1.2, 0.01)
    # V7 (largest local s): slope 2.5 over |E| 3-4 %, 0.8 elsewhere.
    r = member("V7", "v7_case", history(0.06, [(0.0, 0.8), (0.03, 2.5), (0.04, 0.8)], h0=0.0, n=400))
    near("peak", r.s, 2.5, 0.05)
    if not 0.03 <= r.window.at <= 0.04:
        fails.append(f"window case peak: at |E| = {r.window.at}, expected in [3 %, 4 %]")
    # Not reached: a run that ends at |E| = 5 % has no 6-8 % value.
    r = member("F1", "f1_short", history(0.05, [(0.0, 0.5)]))
    if r.window.nc is None or "ends at |E| = 5.00 %" not in r.window.nc or np.isfinite(r.s):
        fails.append(f"window case not reached: nc = {r.window.nc}, s = {r.s}")
    # Collapse stop: not comparable whatever its rows.
    r = member("F1", "f1_collapse", history(0.10, [(0.0, 0.5)]),
               stop="failure: the platens are 0.0017 m apart (6 % of the initial height), less than one "
                    "ball diameter (0.0019 m): the specimen collapsed (set run.failure_rate_ratio ...)")
    if r.window.nc is None or "collapsed" not in r.window.nc:
        fails.append(f"window case collapse: nc = {r.window.nc}")
    # Gauges lost: the radial strain reads 0 from row 150 on (and so H = e33 there).
    cols = history(0.10, [(0.0, 0.5)])
    cols["radial_strain"][150:] = 0.0
    cols["volumetric_strain"][150:] = cols["axial_strain"][150:]
    r = member("F1", "f1_gauges", cols)
    if r.window.n != 150:
        fails.append(f"window case gauges: {r.window.n} comparable rows, expected 150")
    cols = history(0.10, [(0.0, 0.5)])
    cols["radial_gauges_in_contact"] = np.where(np.arange(200) < 120, 12.0, 0.0)
    if member("F1", "f1_gauge_column", cols).window.n != 120:
        fails.append("window case gauge column: rows with no gauge in contact kept")
    # Terminal burst: the last 10 rows 50 x faster.
    cols = history(0.10, [(0.0, 0.5)])
    for k in ("axial_strain", "radial_strain", "volumetric_strain", "distortional_strain"):
        c = cols[k]
        c[190:] = c[189] + 50 * (c[190:] - c[189])
    r = member("F1", "f1_burst", cols)
    if r.window.n != 190:
        fails.append(f"window case burst: {r.window.n} comparable rows, expected 190")
    return fails


def steady_member(exp, name, s, **kw):
    return member(exp, name, history(0.03, [(0.0, -0.3), (0.004, s)], h0=0.0), **kw)


def rule_cases():
    """rules.py: each new or tightened rule once where it holds, once where it does not hold
    and once where a judged member is not comparable."""
    fails = []
    # D1 (V9): spread 7.7 % holds, 21 % does not, a contracting member is not comparable.
    for want, ss in (("holds", (0.50, 0.52, 0.54)), ("does not hold", (0.50, 0.56, 0.62))):
        runs = [steady_member("V9", f"v9_q{q}", s) for q, s in zip((400, 700, 1000), ss)]
        expect(fails, f"D1 {want}", sec_creep.v9(Ctx({"V9": runs})), "D1-V9", [want])
    runs = [steady_member("V9", f"v9_q{q}", 0.5) for q in (400, 700)] + [
        member("V9", "v9_q1000", history(0.02, [(0.0, -0.5), (0.01, 0.5)], h0=0.0))]
    expect(fails, "D1 contraction", sec_creep.v9(Ctx({"V9": runs})), "D1-V9", ["not comparable"])
    # D4 (T2): the same rule on q at eta 0.6.
    for want, ss in (("holds", (0.50, 0.52, 0.54)), ("does not hold", (0.40, 0.46, 0.53))):
        runs = [steady_member("T2", f"t2_q{q}", s) for q, s in zip((100, 400, 800), ss)]
        expect(fails, f"D4 {want}", sec_triaxial.t2(Ctx({"T2": runs})), "D4-T2", [want])
    # P3 (E1): 1.5 % spread holds, 3 % does not (E; then nu).
    for want, Es, nus in (("holds", (1.80, 1.82, 1.827), (0.200, 0.202, 0.203)),
                          ("does not hold", (1.80, 1.82, 1.854), (0.200, 0.202, 0.203)),
                          ("does not hold", (1.80, 1.82, 1.827), (0.200, 0.202, 0.206))):
        runs = [member("E1", f"e1_n{n}", {}, n_particles=n,
                       results={"moduli": {"young_Pa": E * 1e9, "poisson": nu}})
                for n, E, nu in zip((3000, 6000, 12000), Es, nus)]
        expect(fails, f"P3 {want} {Es} {nus}", sec_elastic.e1(Ctx({"E1": runs})), "P3-E1", [want])
    # F1 (6-8 %): R2 holds only where s is read inside the window (outside it s falls with mu).
    def f1(mu, s_in, s_out, end=0.10, stop="run.time = 20 s reached"):
        return member("F1", f"f1_bonds20_mu{mu}", history(end, [(0.0, s_out), (0.06, s_in), (0.08, s_out)]),
                      stop=stop)
    v11 = steady_member("V11", "v11_calibrated_uniaxial", 0.4)
    runs = [f1("0", 0.5, 2.0), f1("05", 0.7, 1.5), f1("10", 0.9, 1.0)]
    expect(fails, "R2 window", sec_triaxial.f1(Ctx({"F1": runs, "V11": [v11]})), "R2-F1", ["holds"])
    runs = [f1("0", 0.9, 1.0), f1("05", 0.7, 1.5), f1("10", 0.5, 2.0)]
    expect(fails, "R2 falls", sec_triaxial.f1(Ctx({"F1": runs, "V11": [v11]})), "R2-F1", ["does not hold"])
    runs = [f1("0", 0.5, 2.0), f1("05", 0.7, 1.5), f1("10", 0.9, 1.0, end=0.05)]
    expect(fails, "R2 short", sec_triaxial.f1(Ctx({"F1": runs, "V11": [v11]})), "R2-F1", ["not comparable"])
    # R1 on clumps (C1): s rises with bonds removed; falls; a collapsed member.
    def c1(b, s, stop="run.time = 20 s reached"):
        return member("C1", f"c1_bonds{b}", history(0.10, [(0.0, 0.3), (0.06, s), (0.08, 0.3)]), stop=stop,
                      clumps={"clump_coordination_number": 6.0}, preparation={"coordination_number": 5.5})
    for want, ss in (("holds", (0.5, 0.8, 1.1, 1.3)), ("does not hold", (1.3, 1.1, 0.8, 0.5))):
        runs = [c1(b, s) for b, s in zip((0, 20, 50, 100), ss)]
        expect(fails, f"R1-C1 {want}", sec_triaxial.c1(Ctx({"C1": runs})), "R1-C1", [want])
    runs = [c1(b, s) for b, s in zip((0, 20, 50), (0.5, 0.8, 1.1))] + [
        c1(100, 1.3, stop="failure: the platens are 0.0017 m apart (6 % of the initial height): the specimen "
                          "collapsed")]
    expect(fails, "R1-C1 collapse", sec_triaxial.c1(Ctx({"C1": runs})), "R1-C1", ["not comparable"])
    # A judged member still to run (not in the store, or stale): the verdict waits, though the
    # other three would decide it.
    for stale in (False, True):
        runs = [c1(b, s) for b, s in zip((0, 20, 100), (0.5, 0.8, 1.3))]
        runs.insert(2, Run("/nonexistent", "C1", "c1_bonds50", None, stale=stale))
        expect(fails, f"R1-C1 member to run (stale {stale})", sec_triaxial.c1(Ctx({"C1": runs})), "R1-C1",
               ["undecided"])
    # V3: s and -de11/de33 = r rise together (s = 3 (2 r - 1) / (2 (1 + r)), SPEC 8), so both R1 rules
    # of V3 hold, and fail, together here.
    for want, ss in (("holds", (0.2, 0.3, 0.5)), ("does not hold", (0.5, 0.3, 0.2))):
        v1 = steady_member("V1", "v1_burgers_creep", ss[0])
        runs = [steady_member("V3", f"v3_missing{p}", s) for p, s in zip(("10", "25"), ss[1:])]
        sec = sec_creep.v3(Ctx({"V1": [v1], "V3": runs}))
        expect(fails, f"R1-V3 {want}", sec, "R1-V3", [want])
        expect(fails, f"R1-V3-slope {want}", sec, "R1-V3-slope", [want])
    # V4: progressive breakage before a failure point; breakage at loading; one runaway.
    def v4(broken, accel=True, stop="run.time = 20 s reached"):
        cols = history(0.03, [(0.0, 0.3)], h0=0.0)
        if accel:
            for k in ("axial_strain", "radial_strain", "volumetric_strain", "distortional_strain"):
                c = cols[k]
                c[180:] = c[179] + 40 * (c[180:] - c[179])
        e = np.abs(cols["axial_strain"])
        cols["bonds/broken"] = broken(e / e[180])
        return member("V4", "v4_breakage", cols, stop=stop, contacts={"bonds_made": 10000})
    expect(fails, "P4 progressive", sec_creep.v4(Ctx({"V4": [v4(lambda x: 1000 * np.clip(x, 0, 1) ** 2)]})),
           "P4-V4", ["holds"])
    # 2.5 % of the bonds made broken on loading (the other P4 thresholds met).
    expect(fails, "P4 at loading", sec_creep.v4(Ctx({"V4": [v4(lambda x: 250 + 750 * np.clip(x, 0, 1) ** 2)]})),
           "P4-V4", ["does not hold"])
    expect(fails, "P4 runaway", sec_creep.v4(Ctx({"V4": [v4(lambda x: 1000 * np.clip(x, 0, 1), accel=False,
                                                             stop="failure: the specimen collapsed")]})),
           "P4-V4", ["not comparable"])
    # S1 (V2): every scale judged; an error of 2 % at the largest scale alone fails it.
    base = history(0.01, [(0.0, -0.2)], n=400, t_end=2.0)
    runs = []
    for scale, err in (("1e0", 0.0), ("1e1", 0.001), ("1e5", 0.02)):
        cols = {k: v.copy() for k, v in base.items()}
        cols["axial_strain"] = cols["axial_strain"] * (1 + err)
        runs.append(member("V2", f"v2_density_{scale}", cols, wall_time_s=100.0 / float(scale)))   # 10 x faster at 1e1
    expect(fails, "S1 1e5", sec_creep.v2(Ctx({"V2": runs})), "S1-V2", ["does not hold"])
    return fails
