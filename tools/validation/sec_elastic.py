"""Report sections E1-E4 and the mean-field check (SPEC 8 moduli, Eq. 5.2, 5.15-5.16)."""
import math

import numpy as np

from .core import Section, nums, s_cells, spearman, usable
from .data import finite, fmt
from .rules import WINDOWS, th
from .windows import not_comparable
from .plots import pct, pct_abs

GPa = 1e9


def moduli(r):
    g = lambda k: r.res("moduli", k)  # noqa: E731
    return g("young_Pa") / GPa, g("poisson"), g("bulk_Pa") / GPa, g("mean_field_bulk_Pa") / GPa


def e1(ctx):
    sec = Section("E1", "elastic uniaxial compression, size effect")
    runs = sorted(ctx.runs("E1"), key=lambda r: r.balls)
    rows, N, cols = [], [], []
    for r in runs:
        E, nu, K, Kmf = moduli(r)
        rows.append([r.name, r.balls, E, nu, K, Kmf, r.res("moduli", "stress_fit", "r2"), r.s,
                     r.coordination, r.status_text(), r.wall_s])
        N.append(r.balls)
        cols.append((E, nu, K, Kmf))
    sec.table(["member", "balls", "E (GPa)", "nu", "K (GPa)", "mean-field K (GPa)", "R^2 stress fit",
               "s", "coordination (spheres)", "status", "wall (s)"], rows)
    E, nu, K, Kmf = (list(c) for c in zip(*cols)) if cols else ([], [], [], [])
    sec.fig(ctx.figs.series("e1_moduli.png", "E1: moduli against specimen size",
                            {"E": (N, E), "K": (N, K), "mean-field K (Eq. 5.15)": (N, Kmf)},
                            "balls", "modulus (GPa)", logx=True), "E1 moduli against size")
    sec.fig(ctx.figs.series("e1_poisson.png", "E1: Poisson's ratio against specimen size",
                            {"nu": (N, nu)}, "balls", "nu (-)", logx=True), "E1 nu against size")
    # "Several thousand": the largest specimens of at least min_balls balls with moduli.
    n_big = th("P3-E1", "n_largest")
    big = [i for i in range(len(N)) if usable(E[i], nu[i]) and N[i] >= th("P3-E1", "min_balls")][-n_big:]
    if len(big) == n_big:
        spread = lambda v: (max(v) - min(v)) / abs(np.mean(v))  # noqa: E731
        e_spread, nu_spread = spread([E[i] for i in big]), spread([nu[i] for i in big])
        sec.verdict("P3-E1", e_spread <= th("P3-E1", "e_spread_max_pct")
                    and nu_spread <= th("P3-E1", "nu_spread_max_pct"),
                    f"over the {n_big} largest specimens ({nums([N[i] for i in big])} balls) E spreads "
                    f"by {100 * e_spread:.1f} % and nu ({nums([nu[i] for i in big])}) by "
                    f"{100 * nu_spread:.1f} %; E from the smallest: {nums(E)} GPa")
    else:
        done, total = ctx.progress("E1")
        sec.verdict("P3-E1", False if done == total else None,
                    f"three sizes of at least 3000 balls with moduli are needed, "
                    f"{len(big)} {'are' if len(big) != 1 else 'is'} there"
                    + (f" ({nums([N[i] for i in big])} balls)" if big else "")
                    + ("" if done == total else f"; E1 has {done} of its {total} jobs"))
    return sec


def e2(ctx):
    sec = Section("E2", "loading rate")
    runs = ctx.runs("E2")
    rows, v, d = [], [], []
    for r in runs:
        code = r.name.split("_v")[1]
        speed = float("0." + code[1:]) if code.startswith("0") else float(code)
        ps = lambda k: r.res("platen_stresses", k)  # noqa: E731
        rows.append([fmt(speed), ps("top_Pa") / 1e6, ps("bottom_Pa") / 1e6, ps("relative_difference"),
                     ps("mean_relative_difference"), r.balls, r.status_text(), r.wall_s])
        v.append(speed)
        d.append(abs(ps("mean_relative_difference")))
    sec.table(["top platen speed (m/s)", "top stress (MPa)", "bottom stress (MPa)",
               "relative difference at the end", "mean over the second half", "balls", "status",
               "wall (s)"], rows)
    sec.fig(ctx.figs.series("e2_platen_difference.png", "E2: top against bottom platen stress",
                            {"|top - bottom| / mean, second half": (v, d)}, "top platen speed (m/s)",
                            "relative difference (-)", logx=True, logy=True), "E2 platen stresses")
    sec.fig(ctx.figs.curves("e2_stress_strain.png", "E2: top platen stress", runs, "axial_strain",
                            "walls/top/stress", "|axial strain| (%)", "top platen stress (MPa)",
                            fx=pct_abs, fy=lambda y, r: y / 1e6), "E2 stress-strain")
    sec.text("SPEC 10 lists no loading-rate behaviour; the table is SPEC 9's comparison.")
    return sec


def e3_members(ctx):
    out = []
    for r in ctx.runs("E3"):
        ks_code, r_code = r.name[len("e3_ks"):].split("_r")
        ks = {"05": 0.5}.get(ks_code, float(ks_code))
        ratio = float(r_code) / 10
        out.append((r, ks, ks / ratio, ratio))
    return out


def e3(ctx):
    sec = Section("E3", "stiffness sweep")
    mem = e3_members(ctx)
    rows = []
    for r, ks, kn, ratio in mem:
        E, nu, K, Kmf = moduli(r)
        rows.append([fmt(ks), fmt(kn), fmt(ratio), E, nu, K, Kmf, K / Kmf, r.s, r.coordination,
                     r.res("bonds_broken"), f"{fmt(r.res('moduli', 'stress_fit', 'r2'), 4)} / "
                     f"{fmt(r.res('moduli', 'radial_fit', 'r2'), 4)}", r.wall_s])
    sec.table(["Ks (MN/m)", "Kn (MN/m)", "Ks/Kn", "E (GPa)", "nu", "K (GPa)", "mean-field K (GPa)",
               "K / mean-field", "s", "coordination", "bonds broken", "R^2 (E / nu fit)", "wall (s)"],
              rows)
    levels = sorted({ks for _, ks, _, _ in mem})
    by = {ks: [(ratio, kn, r) for r, k, kn, ratio in mem if k == ks] for ks in levels}
    sec.fig(ctx.figs.series("e3_poisson.png", "E3: Poisson's ratio against Ks/Kn",
                            {f"Ks = {fmt(ks)} MN/m": ([a for a, _, _ in v], [moduli(r)[1] for _, _, r in v])
                             for ks, v in by.items()}, "Ks/Kn (-)", "nu (-)"), "E3 nu against Ks/Kn")
    sec.fig(ctx.figs.series("e3_bulk.png", "E3: bulk modulus against Kn",
                            {f"Ks = {fmt(ks)} MN/m": ([kn for _, kn, _ in v], [moduli(r)[2] for _, _, r in v])
                             for ks, v in by.items()}, "Kn (MN/m)", "K (GPa)", logx=True, logy=True),
            "E3 K against Kn")
    # P1: nu at each Ks/Kn over the Ks levels.
    ratios = sorted({ratio for *_, ratio in mem})
    spreads, nus = [], []
    for a in ratios:
        v = [moduli(r)[1] for r, _, _, ratio in mem if ratio == a and usable(moduli(r)[1])]
        if len(v) >= 2:
            spreads.append(max(v) - min(v))
            nus.append(np.mean(v))
    if spreads and len(nus) >= 2:
        x, y = max(spreads), max(nus) - min(nus)
        sec.verdict("P1-E3", x <= th("P1-E3", "spread_max") and y >= th("P1-E3", "change_min"),
                    f"at each Ks/Kn ({nums(ratios)}) nu differs across the Ks levels by at most "
                    f"{x:.3f} while it changes by {y:.3f} over Ks/Kn")
    else:
        sec.verdict("P1-E3", None, "needs two Ks levels at one Ks/Kn")
    # P2: log K = a log Kn + b log Ks + c.
    pts = [(math.log(kn), math.log(ks), math.log(moduli(r)[2])) for r, ks, kn, _ in mem
           if usable(moduli(r)[2]) and moduli(r)[2] > 0]
    if len(pts) >= 4:
        A = np.array([[p[0], p[1], 1.0] for p in pts])
        a, b, _ = np.linalg.lstsq(A, np.array([p[2] for p in pts]), rcond=None)[0]
        sec.verdict("P2-E3", abs(a - 1) <= th("P2-E3", "a_tol") and abs(b) <= th("P2-E3", "b_max"),
                    f"fit K ~ Kn^a Ks^b over {len(pts)} members: a = {a:.3f}, b = {b:.3f}")
    else:
        sec.verdict("P2-E3", None, "needs four members with a bulk modulus")
    # K4 is not judged on E3: its s is not a rule quantity (rules.REMOVED["K4-E3"]).
    return sec


def mean_field(ctx):
    sec = Section("MF", "mean-field bulk modulus (Eq. 5.15)")
    sec.text("K = 2 Ns C R^2 kn / 9 with Ns = (1 - n) / (4/3 pi R^3) (SPEC 8, Eq. 5.13-5.15), from each "
             "specimen's measured coordination number C and porosity n (mean of the two measurement "
             "spheres at the end of the test; `results.moduli.mean_field_bulk_Pa`), kn the contact "
             "normal stiffness the law uses (`contact.stiffness`: the per-ball Kn in series, Kn/2, or "
             "the contact value itself, which the E scenes give since a9a8ae9, SPEC 11).")
    rows, series = [], {}
    for exp, members in (("E3", [(r, f"Ks/Kn {fmt(a)}, Kn {fmt(kn)}") for r, _, kn, a in e3_members(ctx)]),
                         ("E1", [(r, r.name) for r in sorted(ctx.runs("E1"), key=lambda r: r.balls)])):
        xs, ys = [], []
        for r, label in members:
            _, _, K, Kmf = moduli(r)
            n = 0.5 * (r.res("sphere_lower", "porosity") + r.res("sphere_upper", "porosity"))
            rows.append([exp, label, r.balls, r.coordination, n, K, Kmf, K / Kmf])
            xs.append(Kmf)
            ys.append(K)
        series[exp] = (xs, ys)
    sec.table(["experiment", "member", "balls", "C (spheres)", "porosity n", "K (GPa)",
               "mean-field K (GPa)", "K / mean-field"], rows)
    sec.fig(ctx.figs.series("mean_field.png", "Measured against mean-field bulk modulus", series,
                            "mean-field K, Eq. 5.15 (GPa)", "measured K (GPa)", logx=True, logy=True,
                            diagonal=True, scatter=True), "K against mean field")
    q = [row[7] for row in rows if row[0] == "E3" and usable(row[7])]
    if q:
        sec.verdict("M1-MF", all(th("M1-MF", "lo") <= x < th("M1-MF", "hi") for x in q),
                    f"K / mean-field K over the {len(q)} E3 members: mean {np.mean(q):.3f}, range "
                    f"{min(q):.3f}-{max(q):.3f}")
    else:
        sec.verdict("M1-MF", None, "needs E3 moduli")
    return sec


def e4(ctx):
    sec = Section("E4", "Kc/Kt and dilation")
    runs = {r.name: r for r in ctx.runs("E4")}
    series = lambda v, keep=lambda k: True: [runs[f"e4{v}_ratio{k}"] for k in ratios  # noqa: E731
                                              if f"e4{v}_ratio{k}" in runs and keep(k)]
    ratios = sorted({int(n.split("ratio")[1]) for n in runs})
    s = {v: [runs[f"e4{v}_ratio{k}"].s if f"e4{v}_ratio{k}" in runs else float("nan") for k in ratios]
         for v in "abc"}
    rows = []
    for i, k in enumerate(ratios):
        get = lambda v, f: f(runs[f"e4{v}_ratio{k}"]) if f"e4{v}_ratio{k}" in runs else float("nan")  # noqa: E731
        rows.append([k] + [fmt(s[v][i]) for v in "abc"]
                    + [" / ".join(fmt(get(v, lambda r: r.res("radial_strain")), 3) for v in "abc"),
                       " / ".join(fmt(get(v, lambda r: r.coordination), 3) for v in "abc")])
    sec.text("s of E4 is read at its window: " + WINDOWS["steady"]["text"] + " (rules.py, windows.py); "
             "the |E| range and flag of each member follow the table.")
    sec.table(["Kc/Kt", "(a) Ks = Kc: s", "(b) Ks = Kt: s", "(c) Kt = Kc, Kc/Ks: s",
               "radial strain at the end (a / b / c)", "coordination (a / b / c)"], rows)
    sec.table(["member", "s at the window", "|E| read", "flag", "engine's s (2nd half)"],
              [[r.name] + s_cells(r) + [fmt(r.s_stored)] for r in runs.values()])
    sec.fig(ctx.figs.series("e4_dilation.png", "E4: dilation gradient against stiffness ratio",
                            {"(a) Ks = Kc": (ratios, s["a"]), "(b) Ks = Kt": (ratios, s["b"]),
                             "(c) Kt = Kc, ratio Kc/Ks": (ratios, s["c"])},
                            "Kc/Kt ((c): Kc/Ks)", "s = dH/d|E| (-)", logx=True, hline=0),
            "E4 s against Kc/Kt")
    sec.fig(ctx.figs.curves("e4a_volumetric.png", "E4 (a): H against |E|",
                            [runs[n] for n in runs if n.startswith("e4a")], "distortional_strain",
                            "volumetric_strain", "|distortional strain E| (%)", "volumetric strain H (%)",
                            fx=pct_abs, fy=pct), "E4a H against E")
    if 1 in ratios:
        v1 = [s[v][0] for v in "abc"]
        sec.verdict("K1-E4", max(finite(v1), default=0) < th("K1-E4", "s_max"),
                    f"s at Kc/Kt = 1: {nums(v1)}", need=v1,
                    nc=not_comparable([r for v in "abc" for r in series(v, lambda k: k == 1)]))
    for v in "ab":
        rho = spearman(ratios, s[v])
        sec.verdict("K2-E4", usable(rho) and rho >= th("K2-E4", "rho_min") and usable(s[v][-1])
                    and s[v][-1] > th("K2-E4", "s_last_min"),
                    f"({v}) s = {nums(s[v])} for Kc/Kt = {nums(ratios)}: rank correlation {fmt(rho)}",
                    need=s[v], nc=not_comparable(series(v)))
        level_off(sec, "K3-E4", f"({v})", ratios, s[v], nc=not_comparable(series(v)))
    more = [sb - sa for sa, sb, k in zip(s["a"], s["b"], ratios) if k > 1 and usable(sa, sb)]
    sec.verdict("K4-E4ab", bool(more) and min(more) > th("K4-E4ab", "gain_min"),
                f"s(b, Ks = Kt) - s(a, Ks = Kc) at Kc/Kt > 1: {nums(more)}", need=more + s["a"] + s["b"],
                nc=not_comparable(series("a", lambda k: k > 1) + series("b", lambda k: k > 1)))
    why_a_catches_up(sec, ratios, s)
    rho = spearman(ratios, s["c"])
    sec.verdict("K4-E4c", usable(rho) and rho >= th("K4-E4c", "rho_min"),
                f"(c) s = {nums(s['c'])} against Kc/Ks = {nums(ratios)} (shear stiffness falling): rank "
                f"correlation {fmt(rho)}", need=s["c"], nc=not_comparable(series("c")))
    return sec


def decade_gain(ratios, s, i):
    """Gain of s per decade of the ratio from point i - 1 to point i."""
    return (s[i] - s[i - 1]) / math.log10(ratios[i] / ratios[i - 1])


def why_a_catches_up(sec, ratios, s):
    """Where (b) is not above (a): the numbers that say whether (b) has levelled off (K3)
    while (a), with the stiffer shear springs, still gains."""
    fail = [i for i, k in enumerate(ratios) if k > 1 and i > 0 and usable(s["a"][i], s["b"][i])
            and usable(s["a"][i - 1], s["b"][i - 1]) and s["b"][i] <= s["a"][i]]
    for i in fail:
        ga, gb = decade_gain(ratios, s["a"], i), decade_gain(ratios, s["b"], i)
        below = all(s["b"][j] > s["a"][j] for j in range(i) if ratios[j] > 1)
        sec.text(f"Where (b) is not above (a), at Kc/Kt = {fmt(ratios[i])}: s(a) = {fmt(s['a'][i])}, "
                 f"s(b) = {fmt(s['b'][i])}. From Kc/Kt = {fmt(ratios[i - 1])} to {fmt(ratios[i])} (b) "
                 f"gains {fmt(gb)} per decade of the ratio and (a) {fmt(ga)}"
                 + (": (b), whose soft shear springs let the balls roll past each other early, has "
                    "levelled off (K3) while (a) still rises, so (a) reaches (b)'s plateau"
                    + ("; at every lower ratio above 1 the lower shear stiffness gives the larger s."
                       if below else ".") if ga > 2 * abs(gb) else "."))


def level_off(sec, rule_id, label, ratios, s, nc=None):
    """K3: gain of s per decade of the ratio over the last interval < over the first one."""
    pts = [(k, x) for k, x in zip(ratios, s) if usable(x) and k > 0]
    if len(pts) < 3:
        sec.verdict(rule_id, None, f"{label} needs three ratios", nc=nc)
        return
    first = (pts[1][1] - pts[0][1]) / math.log10(pts[1][0] / pts[0][0])
    last = (pts[-1][1] - pts[-2][1]) / math.log10(pts[-1][0] / pts[-2][0])
    sec.verdict(rule_id, last < first,
                f"{label} gain of s per decade of the ratio: {fmt(first)} from {fmt(pts[0][0])} to "
                f"{fmt(pts[1][0])}, {fmt(last)} from {fmt(pts[-2][0])} to {fmt(pts[-1][0])}", need=s, nc=nc)


SECTIONS = [e1, e2, e3, mean_field, e4]
