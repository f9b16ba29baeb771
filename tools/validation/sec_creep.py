"""Report sections V1-V11: uniaxial creep (SPEC 9; strains and s of SPEC 8, Eq. 5.18, 6.2)."""

import numpy as np

from .core import Section, ensemble_rows, nums, rate, s_cells, spearman, usable
from .data import NAN, finite, fmt
from .plots import pct, pct_abs, rel_time
from .rules import RULES, WINDOWS, th, window_of
from .windows import local_curve, not_comparable
from .scenes import scene_table
from .sec_elastic import level_off

CREEP_HEAD = ["member", "balls", "status", "simulated (s)", "axial strain", "radial strain", "H", "E",
              "s at the window", "|E| read", "flag", "engine's s (2nd half)", "coordination",
              "bonds broken / intact", "wall (s)"]


def creep_row(r, first=None):
    return [first or r.name, r.balls, r.status_text(), r.get("simulated_time_s"), r.res("axial_strain"),
            r.res("radial_strain"), r.res("volumetric_strain"), r.res("distortional_strain")] + s_cells(r) + [
            f"{fmt(r.s_stored)} ({fmt(r.res('dilation_gradient', 'r2'), 3)})", r.coordination,
            f"{fmt(r.res('bonds_broken'))} / {fmt(r.res('bonds_intact'))}", r.wall_s]


def window_note(exp_id):
    return f"s of {exp_id} is read at its window: {WINDOWS[window_of(exp_id)]['text']} (rules.py, windows.py)."


def creep_figs(sec, ctx, tag, runs, label=None):
    """Creep curves (|axial strain| against time), radial against axial, H against |E|."""
    f = ctx.figs
    sec.fig(f.curves(f"{tag}_creep.png", f"{tag.upper()}: creep curves", runs, "time", "axial_strain",
                     "time in the main stage (s)", "|axial strain| (%)", label, rel_time, pct_abs),
            f"{tag} creep curves")
    sec.fig(f.curves(f"{tag}_radial_axial.png", f"{tag.upper()}: radial against axial strain", runs,
                     "axial_strain", "radial_strain", "axial strain e33 (%)", "radial strain e11 (%)",
                     label, pct, pct), f"{tag} radial against axial strain")
    sec.fig(f.curves(f"{tag}_volumetric.png", f"{tag.upper()}: volumetric against distortional strain",
                     runs, "distortional_strain", "volumetric_strain", "|distortional strain E| (%)",
                     "volumetric strain H (%)", label, pct_abs, pct), f"{tag} H against |E|")
    sec.fig(f.curves(f"{tag}_local_s.png", f"{tag.upper()}: local dilation gradient s(|E|), comparable rows, |E| <= 15 %",
                     runs, "distortional_strain", "volumetric_strain", "|distortional strain E| (%)",
                     "local s = dH/d|E| (-)", label, lambda x, r: local_curve(r)[0],
                     lambda y, r: local_curve(r)[1]), f"{tag} local s")


def creep_parts(sec, r):
    """B1 from one creep curve: instantaneous, delayed elastic (decelerating) and steady parts."""
    t, e = r.hist("time"), r.hist("axial_strain")
    if not r.ok or t is None or len(t) < 20:
        sec.verdict("B1-creep", None, f"{r.name}: needs a creep record", nc=not_comparable([r], s=False))
        return
    t = t - t[0]
    T, e_end = t[-1], abs(e[-1])
    e_inst = abs(np.interp(0.02 * T, t, e))
    early, q3, late = rate(t, e, 0.02 * T, 0.1 * T), rate(t, e, 0.5 * T, 0.75 * T), rate(t, e, 0.75 * T, T)
    b = lambda k: th("B1-creep", k)  # noqa: E731
    ok = (e_inst >= b("inst_min_pct") * e_end and early >= b("early_over_late_min") * late and late > 0
          and abs(q3 - late) <= b("steady_tol_pct") * q3)
    sec.verdict("B1-creep", ok,
                f"{r.name}: |axial strain| at 2 % of the record {fmt(e_inst)} = {100 * e_inst / e_end:.0f} % "
                f"of the final {fmt(e_end)}; rate over 2-10 % of the record {fmt(early)} 1/s against "
                f"{fmt(late)} 1/s over the last quarter; third-quarter rate {fmt(q3)} 1/s",
                nc=not_comparable([r], s=False))


def simple(exp_id, title, tag, b1=False, note=None):
    def section(ctx):
        sec = Section(exp_id, title)
        if note:
            sec.text(note)
        runs = ctx.runs(exp_id)
        sec.text(window_note(exp_id))
        sec.table(CREEP_HEAD, [creep_row(r) for r in runs])
        creep_figs(sec, ctx, tag, runs)
        if b1:
            for r in runs[:1]:
                creep_parts(sec, r)
        return sec
    return section


def number_after(name, key):
    return float(name.split(key)[1].split("_")[0])


def v2(ctx):
    sec = Section("V2", "density scaling")
    runs = ctx.runs("V2")
    ref = next((r for r in runs if r.name.endswith("1e0") and r.ok), None)
    rows, scales, errs, speed = [], [], [], []
    for r in runs:
        scale = float(r.name.split("_")[-1])
        err = mx = NAN
        if ref is not None and r.ok:
            t0, e0 = rel_time(ref.hist("time")), ref.hist("axial_strain")
            t, e = rel_time(r.hist("time")), r.hist("axial_strain")
            keep = t0 >= th("S1-V2", "skip_pct") * t0[-1]
            ei = np.interp(t0[keep], t, e)
            err = float(np.sqrt(np.mean((ei - e0[keep]) ** 2) / np.mean(e0[keep] ** 2)))
            mx = float(np.max(np.abs(ei - e0[keep])) / np.max(np.abs(e0[keep])))
        up = ref.get("wall_time_s") / r.get("wall_time_s") if ref is not None and r.ok else NAN
        rows.append([fmt(scale), r.get("n_steps"), r.get("timestep_s"), r.get("wall_time_s"), up,
                     r.res("axial_strain"), r.res("radial_strain"), r.s, r.res("unbalanced_force_ratio"),
                     f"{100 * err:.2f} %" if usable(err) else "-", f"{100 * mx:.2f} %" if usable(mx) else "-"])
        scales.append(scale)
        errs.append(err)
        speed.append(up)
    sec.table(["density scale", "steps", "timestep (s)", "main-stage wall (s)", "speed-up", "axial strain",
               "radial strain", "s", "unbalanced force ratio", "rel. L2 error of e33(t), t >= 10 %",
               "largest error / max |e33|"], rows)
    creep_figs(sec, ctx, "v2", runs)
    sec.fig(ctx.figs.series("v2_error.png", "V2: error of the creep curve against density scale",
                            {"rel. L2 error of e33(t), t >= 10 % of the record": (scales, errs)},
                            "density scale", "error against the unscaled run (-)", logx=True, logy=True),
            "V2 error")
    sec.fig(ctx.figs.series("v2_speedup.png", "V2: speed-up against density scale",
                            {"main-stage wall time of 1e0 / of the member": (scales, speed)},
                            "density scale", "speed-up (-)", logx=True, logy=True), "V2 speed-up")
    # Every scaled member of the tier (SPEC 9: 10 ... 1e5), none left out.
    scaled = [(s, e, u) for s, e, u in zip(scales, errs, speed) if s > 1]
    good = [x for x in scaled if usable(x[1], x[2])]
    if good:
        worst = max(e for _, e, _ in good)
        top = max(good)
        missing = [fmt(s) for s, e, u in scaled if not usable(e, u)]
        sec.verdict("S1-V2", (worst <= th("S1-V2", "err_max_pct") and top[2] >= th("S1-V2", "speedup_min"))
                    if not missing else None,
                    f"largest rel. L2 error of e33(t) after the first {100 * th('S1-V2', 'skip_pct'):g} % of "
                    f"the record over scales {nums([s for s, _, _ in good])}: {100 * worst:.2f} %; speed-up "
                    f"at {fmt(top[0])}: {fmt(top[2])}" + (f"; scales {', '.join(missing)} missing" if missing else ""),
                    nc=not_comparable(runs, s=False))
    else:
        sec.verdict("S1-V2", None, "needs the unscaled member and a scaled one")
    return sec


def sweep(exp_id, title, tag, key, xlabel, spec_first=None, logx=False):
    """A creep sweep over one parameter parsed from the member name: table, figures, s(x)."""
    def section(ctx):
        sec = Section(exp_id, title)
        runs = ctx.runs(exp_id)
        extra = ctx.runs(spec_first[0])[:1] if spec_first else []
        pts = [(spec_first[1], r) for r in extra] + [(number_after(r.name, key), r) for r in runs]
        sec.text(window_note(exp_id))
        sec.table([xlabel] + CREEP_HEAD, [[fmt(x)] + creep_row(r) for x, r in pts])
        creep_figs(sec, ctx, tag, [r for _, r in pts])
        x, s = [p[0] for p in pts], [p[1].s for p in pts]
        sec.fig(ctx.figs.series(f"{tag}_s.png", f"{exp_id}: dilation gradient against {xlabel}",
                                {"s": (x, s)}, xlabel, "s = dH/d|E| (-)", logx=logx, hline=0),
                f"{exp_id} s against {xlabel}")
        sec.x, sec.s, sec.runs = x, s, [p[1] for p in pts]
        return sec
    return section


def v3(ctx):
    sec = sweep("V3", "missing bonds", "v3", "missing", "bonds removed (%)", ("V1", 0.0))(ctx)
    rho = spearman(sec.x, sec.s)
    got = finite(sec.s)
    sec.verdict("R1-V3", usable(rho) and rho > th("R1-V3", "rho_min") and len(got) >= 2 and got[-1] > got[0],
                f"s = {nums(sec.s)} for {nums(sec.x)} % removed (0 %: V1): rank correlation {fmt(rho)}",
                need=sec.s, nc=not_comparable(sec.runs))
    # -de11/de33 over the rows s is read from (the steady window of each member).
    nu = [radial_axial(r) for r in sec.runs]
    sec.table(["bonds removed (%)", "member", "-de11/de33 over the rows of s"],
              [[fmt(x), r.name, fmt(v, 3)] for x, r, v in zip(sec.x, sec.runs, nu)])
    rho = spearman(sec.x, nu)
    got = finite(nu)
    sec.verdict("R1-V3-slope", usable(rho) and rho > th("R1-V3-slope", "rho_min") and len(got) >= 2
                and got[-1] > got[0],
                f"-de11/de33 = {nums(nu)} for {nums(sec.x)} % removed (0 %: V1): rank correlation {fmt(rho)}",
                need=nu, nc=not_comparable(sec.runs))
    return sec


def radial_axial(r):
    """Least-squares slope of -e11 against e33 over the rows the member's s is read from."""
    e11, e33 = r.hist("radial_strain"), r.hist("axial_strain")
    if not r.ok or e11 is None or r.window.nc:
        return NAN
    rows = r.window.rows
    x, y = e33[rows], -e11[rows]
    return float(np.polyfit(x, y, 1)[0]) if len(x) >= 2 and np.ptp(x) > 0 else NAN


def v4(ctx):
    sec = Section("V4", "progressive bond breakage")
    runs = ctx.runs("V4")
    rows = []
    for r in runs:
        made = r.get("contacts", "bonds_made")
        broken = r.res("bonds_broken")
        rows.append(creep_row(r) + [f"{100 * broken / made:.1f} %" if usable(broken) and made else "-"])
    sec.table(CREEP_HEAD + ["broken / made"], rows)
    sec.fig(ctx.figs.curves("v4_breakage.png", "V4: broken bonds against axial strain", runs,
                            "axial_strain", "bonds/broken", "|axial strain| (%)", "broken bonds (-)",
                            fx=pct_abs), "V4 broken bonds")
    creep_figs(sec, ctx, "v4", runs)
    for r in runs[:1]:
        progressive(sec, r)
    return sec


def failure_point(t, e):
    """Row of the failure point (rules.py, P4-V4): the first row, after the first 10 % of the
    record, whose interval's |axial strain| rate exceeds rate_ratio x the slowest rate before
    it (None: none)."""
    dt = np.diff(t)
    r = np.where(dt > 0, np.abs(np.diff(e)) / np.where(dt > 0, dt, 1), np.inf)
    k = max(1, len(t) // 10)
    slowest = np.minimum.accumulate(r[k:])
    for i in range(1, len(slowest)):
        if r[k + i] > th("P4-V4", "rate_ratio") * slowest[i - 1] > 0:
            return k + i
    return None


def progressive(sec, r):
    """P4: broken bonds grow over a range of axial strain before the failure point."""
    t, e, b = r.hist("time"), r.hist("axial_strain"), r.hist("bonds/broken")
    made = r.get("contacts", "bonds_made", default=0) or 0
    if not r.ok or t is None or b is None or len(t) < 10 or not made:
        sec.verdict("P4-V4", None, f"{r.name}: needs a record of broken bonds")
        return
    e = np.abs(e)
    i = failure_point(t, e)
    if i is None:
        why = ("one runaway to the platen-collapse stop, no failure point before it"
               if r.window.member else f"no failure point in the record (ends at |axial strain| {100 * e[-1]:.2f} %)")
        sec.verdict("P4-V4", None, f"{r.name}: axial strain rate never above {th('P4-V4', 'rate_ratio')} x "
                    "its slowest value", nc=[f"{r.name}: {why}"])
        return
    ef, bf = e[i], b[i]
    at = lambda frac: float(np.interp(frac * ef, e[:i + 1], b[:i + 1]))  # noqa: E731 (e rises in creep)
    first = lambda n: float(e[np.argmax(b[:i + 1] >= n)])  # noqa: E731
    b10 = at(0.1)
    span = (first(0.9 * bf) - first(0.1 * bf)) / ef if bf > 0 else 0.0
    ok = (bf > 0 and b10 / made <= th("P4-V4", "loading_frac_max_pct")
          and b10 / bf <= th("P4-V4", "early_share_max_pct") and span >= th("P4-V4", "span_min_pct"))
    sec.verdict("P4-V4", ok,
                f"{r.name}: failure point at |axial strain| {100 * ef:.3g} % (t = {t[i] - t[0]:.4g} s) with "
                f"{fmt(bf)} of {fmt(made)} bonds broken; at a tenth of that strain {fmt(b10)} broken "
                f"({100 * b10 / made:.2f} % of those made, {100 * b10 / bf if bf else 0:.0f} % of those at "
                f"failure); 10 % -> 90 % of them over {100 * span:.0f} % of the failure strain")


def v5(ctx):
    sec = sweep("V5", "default Burgers, Kc/Kt via the tension set", "v5", "kckt", "Kc/Kt", logx=True)(ctx)
    if sec.s and sec.x[0] == 1:
        sec.verdict("K1-V5", usable(sec.s[0]) and sec.s[0] < th("K1-V5", "s_max"),
                    f"creep with Kc/Kt = 1 (Table 6.2): s = {fmt(sec.s[0])}", need=sec.s[:1] * 2,
                    nc=not_comparable(sec.runs[:1]))
    rho = spearman(sec.x, sec.s)
    sec.verdict("K2-V5", usable(rho) and rho >= th("K2-V5", "rho_min"),
                f"s = {nums(sec.s)} for Kc/Kt = {nums(sec.x)}: rank correlation {fmt(rho)}", need=sec.s,
                nc=not_comparable(sec.runs))
    return sec


def v8(ctx):
    sec = sweep("V8", "tension factor FT (Kc/Kt = 1/FT)", "v8", "ft", "1/FT = Kc/Kt", logx=True)(ctx)
    rho = spearman(sec.x, sec.s)
    sec.verdict("K2-V8", usable(rho) and rho >= th("K2-V8", "rho_min"),
                f"s = {nums(sec.s)} for Kc/Kt = 1/FT = {nums(sec.x)}: rank correlation {fmt(rho)}", need=sec.s,
                nc=not_comparable(sec.runs))
    level_off(sec, "K3-V8", "V8", sec.x, sec.s, nc=not_comparable(sec.runs))
    return sec


def v9(ctx):
    sec = sweep("V9", "deviator level, uniaxial", "v9", "_q", "axial stress (kPa)")(ctx)
    spread_rule(sec, "D1-V9", sec.runs, sec.x, "kPa")
    return sec


def spread_rule(sec, rule_id, runs, x, unit):
    """D1, D4: (max - min) / |mean| of s over the levels, every s read where H > 0."""
    s_all = [r.s for r in runs]
    s = [v for v in s_all if usable(v)]
    nc = not_comparable(runs, need_positive_h=RULES[rule_id].extra.get("needs_positive_H", False))
    if len(s) >= 2:
        spread = (max(s) - min(s)) / abs(np.mean(s))
        sec.verdict(rule_id, spread <= th(rule_id, "spread_max_pct"),
                    f"s = {nums(s_all)} at {nums(x)} {unit}: (max - min) / |mean| = {100 * spread:.1f} %", nc=nc)
    else:
        sec.verdict(rule_id, None, "needs two levels", nc=nc)


def v7(ctx):
    sec = Section("V7", "long creep")
    runs = ctx.runs("V7")
    rows = []
    for r in runs:
        lo, hi = r.hist("spheres/lower/porosity"), r.hist("spheres/upper/porosity")
        n = 0.5 * (lo + hi) if lo is not None and hi is not None else None
        rows.append(creep_row(r) + [f"{fmt(n[0], 4)} -> {fmt(n[-1], 4)}" if n is not None and len(n) else "-"])
    sec.table(CREEP_HEAD + ["porosity of the spheres, start -> end"], rows)
    creep_figs(sec, ctx, "v7", runs)
    sec.fig(ctx.figs.curves("v7_porosity.png", "V7: density (sphere porosity) against |E|", runs,
                            "distortional_strain", "spheres/lower/porosity", "|distortional strain E| (%)",
                            "porosity, lower sphere (-)", fx=pct_abs), "V7 porosity")
    sec.text(window_note("V7") + " " + "; ".join(
        f"{r.name}: largest local s {fmt(r.s)} at |E| = {100 * r.window.at:.2f} %" for r in runs
        if r.ok and usable(r.s)) + ".")
    return sec


def kc_over_kt(scene, t):
    """Eq. 6.3: the elastic compression stiffness over the secant stiffness of the tensile
    Burgers element at loading time t, Ec [1/Km + t/Cm + (1 - exp(-t Kk/Ck))/Kk] (SPEC 5.4)."""
    b = scene["contact"]["burgers"]
    ten = b["tension"]
    t = np.asarray(t, float)
    return b["compression_stiffness"] * (1 / ten["km"] + t / ten["cm"]
                                         + (1 - np.exp(-t * ten["kk"] / ten["ck"])) / ten["kk"])


def local_slope_in_time(r):
    """(window mid-time in the main stage, dH/d|E|) over sliding tenths of the record."""
    t, E, H = rel_time(r.hist("time")), np.abs(r.hist("distortional_strain")), r.hist("volumetric_strain")
    w = max(2, len(E) // 10)
    mid, s = [], []
    for i in range(0, len(E) - w, max(1, w // 4)):
        dE = E[i + w] - E[i]
        if dE > 0:
            mid.append(0.5 * (t[i] + t[i + w]))
            s.append((H[i + w] - H[i]) / dE)
    return np.array(mid), np.array(s)


def v6(ctx):
    sec = simple("V6", "modified Burgers (Table 6.3)", "v6", b1=True)(ctx)
    runs = [r for r in ctx.runs("V6") if r.ok and r.hist("time") is not None and len(r.hist("time")) >= 20]
    if not runs:
        return sec
    r = runs[0]
    t_mid, s_loc = local_slope_in_time(r)
    scene = scene_table(r.name)
    ratio = kc_over_kt(scene, t_mid)
    film = scene.get("contact", {}).get("film", {}).get("enabled", False)
    sec.text("Kc/Kt(t) is Eq. 6.3 from the scene's Ec and tensile Burgers set: the nominal ratio "
             "of a contact held at constant force since loading began (the engine does not record "
             "each contact's current tension stiffness; "
             + ("the film factor scales each contact's set, so this is the ratio of a fresh film). "
                if film else "the film factor is off, so every tensile contact has these parameters). ")
             + "s is dH/d|E| over sliding tenths of the record, plotted at the window's mid-time.")
    sec.fig(ctx.figs.series("v6_s_kckt.png", "V6: local dilation gradient against Kc/Kt(t)",
                            {r.name: (ratio, s_loc)}, "Kc/Kt(t), Eq. 6.3 (-)",
                            "dH/d|E| over 10 % windows (-)", hline=0), "V6 s against Kc/Kt(t)")
    if len(t_mid):
        pick = sorted({0, len(t_mid) // 2, len(t_mid) - 1})
        sec.table(["window mid-time (s)", "Kc/Kt(t)", "local s"],
                  [[fmt(t_mid[i]), fmt(ratio[i], 3), fmt(s_loc[i], 3)] for i in pick])
        sec.text(f"Rank correlation of the local s with Kc/Kt(t) over {len(t_mid)} windows: "
                 f"{fmt(spearman(list(ratio), list(s_loc)), 3)}.")
    return sec


def v11(ctx):
    sec = Section("V11", "calibrated uniaxial creep")
    runs = ctx.runs("V11")
    sec.table(CREEP_HEAD, [creep_row(r) for r in runs])
    base = [r for r in runs if r.name.startswith("v11_calibrated")]
    sec.text("Ensemble over packing and bond seeds (`run.seed`, `bonds.seed`), mean +- sample sd (min..max):")
    sec.table(["size", "seeds", "axial strain", "radial strain", "H", "s", "coordination"],
              ensemble_rows({"1000 (V-series cylinder)": base}, ENSEMBLE_METRICS))
    creep_figs(sec, ctx, "v11", runs)
    for r in base[:1]:
        creep_parts(sec, r)
    return sec


ENSEMBLE_METRICS = [("axial", lambda r: r.res("axial_strain")), ("radial", lambda r: r.res("radial_strain")),
                    ("H", lambda r: r.res("volumetric_strain")), ("s", lambda r: r.s),
                    ("coordination", lambda r: r.coordination)]

SECTIONS = [simple("V1", "Burgers creep (Table 6.1)", "v1", b1=True), v2, v3, v4, v5,
            v6, v7, v8, v9,
            simple("V10", "film geometry factor", "v10"), v11]
