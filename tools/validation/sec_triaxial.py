"""Report sections T1, T2, F1, F2, C1: triaxial creep (Eq. 7.1-7.2), friction, clumps."""

from .core import Section, ensemble_rows, monotone, nums, spearman, usable
from .data import finite, fmt, mean_sd
from .plots import pct_abs
from .rules import th
from .sec_creep import CREEP_HEAD, ENSEMBLE_METRICS, creep_figs, creep_row, spread_rule, window_note
from .windows import not_comparable

ETA = {"033": 1 / 3, "06": 0.6, "08": 0.8}
TRI_HEAD = ["eta target", "eta measured", "q (kPa)", "P (kPa)"]


def tri_cols(r):
    t = lambda k: r.res("triaxial", k)  # noqa: E731
    return [t("stress_ratio"), t("deviator_stress_Pa") / 1e3, t("confining_stress_Pa") / 1e3]


def sphere_coordination(y, r):
    lo, hi = r.hist("spheres/lower/coordination_number"), r.hist("spheres/upper/coordination_number")
    return 0.5 * (lo + hi) if lo is not None and hi is not None else y


def by_eta(runs, prefix):
    groups = {}
    for r in runs:
        code = r.name[len(prefix):].split("_")[0]
        groups.setdefault(code, []).append(r)
    return {c: groups[c] for c in ETA if c in groups}


def stress_ratio_study(ctx, exp_id, title, prefix, tag):
    """T1 and F2: every seed at three stress ratios; s and coordination against eta."""
    sec = Section(exp_id, title)
    runs = ctx.runs(exp_id)
    groups = by_eta(runs, prefix)
    sec.text(window_note(exp_id))
    sec.table(TRI_HEAD + CREEP_HEAD,
              [[fmt(ETA[c])] + tri_cols(r) + creep_row(r) for c, g in groups.items() for r in g])
    sec.text("Ensemble over packing and bond seeds (`run.seed`, `bonds.seed`), mean +- sample sd (min..max):")
    sec.table(["eta", "seeds"] + [m for m, _ in ENSEMBLE_METRICS],
              ensemble_rows({fmt(ETA[c]): g for c, g in groups.items()}, ENSEMBLE_METRICS))
    eta = [ETA[c] for c in groups]
    s_ms = [mean_sd([r.s for r in g if r.ok]) for g in groups.values()]
    c_ms = [mean_sd([r.coordination for r in g if r.ok]) for g in groups.values()]
    sec.fig(ctx.figs.series(f"{tag}_s_eta.png", f"{exp_id}: dilation gradient against stress ratio",
                            {"s (mean +- sd over seeds)": (eta, [m for m, _ in s_ms], [d for _, d in s_ms])},
                            "stress ratio eta = Sm/q", "s = dH/d|E| (-)", hline=0), f"{exp_id} s against eta")
    seed1 = [g[0] for g in groups.values()]
    sec.fig(ctx.figs.curves(f"{tag}_coordination.png", f"{exp_id}: coordination number against strain",
                            seed1, "axial_strain", "coordination_number", "|axial strain| (%)",
                            "coordination number, spheres (-)", lambda r: r.name, pct_abs,
                            sphere_coordination), f"{exp_id} coordination against strain")
    creep_figs(sec, ctx, tag, seed1)
    s = [m for m, _ in s_ms]
    sec.verdict(f"D2-{exp_id}", monotone(s, increasing=False), f"mean s = {nums(s)} at eta = {nums(eta)}", need=s,
                nc=not_comparable(runs))
    c = [m for m, _ in c_ms]
    sec.verdict("D3-eta", monotone(c, increasing=True),
                f"{exp_id}: mean coordination of the spheres = {nums(c, 4)} at eta = {nums(eta)}, i.e. "
                f"confining stress rising at q fixed", need=c, nc=not_comparable(runs, s=False))
    sec.s_by_eta = dict(zip(groups, s))
    return sec


def t1(ctx):
    return stress_ratio_study(ctx, "T1", "triaxial stress ratio (Table 7.1)", "t1_eta", "t1")


def f2(ctx):
    sec = stress_ratio_study(ctx, "F2", "calibrated dilation (20 % bonds removed, mu 0.7)", "f2_eta", "f2")
    t1s = ctx.done["T1"].s_by_eta if "T1" in ctx.done else {}
    pairs = [(c, s, t1s.get(c)) for c, s in sec.s_by_eta.items()]
    gain = [s - t for _, s, t in pairs if usable(s) and t is not None and usable(t)]
    sec.verdict("R1-F2", bool(gain) and min(gain) > th("R1-F2", "gain_min"),
                f"mean s of F2 minus mean s of T1 (every bond, mu 0.5) at each eta: {nums(gain)}", need=gain,
                nc=not_comparable(ctx.runs("F2") + ctx.runs("T1")))
    return sec


def t2(ctx):
    sec = Section("T2", "triaxial deviator level (eta 0.6)")
    runs = ctx.runs("T2")
    q = [float(r.name.split("_q")[1]) for r in runs]
    sec.text(window_note("T2"))
    sec.table(["q target (kPa)", "eta measured", "q (kPa)", "P (kPa)"] + CREEP_HEAD,
              [[fmt(x)] + tri_cols(r) + creep_row(r) for x, r in zip(q, runs)])
    sec.fig(ctx.figs.series("t2_s_q.png", "T2: dilation gradient and strain against deviator",
                            {"s": (q, [r.s for r in runs]),
                             "|axial strain| x 100": (q, [100 * abs(r.res("axial_strain")) for r in runs])},
                            "deviator q (kPa)", "(-)"), "T2 s against q")
    creep_figs(sec, ctx, "t2", runs)
    c = [r.coordination for r in runs]
    sec.verdict("D3-T2", monotone(c, increasing=True),
                f"coordination of the spheres = {nums(c, 4)} at q = {nums(q)} kPa, P = q (0.6 - 1/3)", need=c,
                nc=not_comparable(runs, s=False))
    spread_rule(sec, "D4-T2", runs, q, "kPa (eta 0.6)")
    return sec


def f1(ctx):
    sec = Section("F1", "friction at unbonded contacts")
    runs = ctx.runs("F1")
    pts = [(int(r.name.split("bonds")[1].split("_")[0]), {"0": 0.0, "05": 0.5, "10": 1.0}[r.name.split("mu")[1]], r)
           for r in runs]
    sec.text(window_note("F1"))
    sec.table(["bonds removed (%)", "mu"] + CREEP_HEAD, [[b, mu] + creep_row(r) for b, mu, r in pts])
    fracs = sorted({b for b, _, _ in pts})
    sec.fig(ctx.figs.series("f1_s_mu.png", "F1: dilation gradient against friction",
                            {f"{b} % removed": ([mu for bb, mu, _ in pts if bb == b], [r.s for bb, _, r in pts if bb == b])
                             for b in fracs}, "friction at unbonded contacts mu", "s = dH/d|E| (-)", hline=0),
            "F1 s against mu")
    creep_figs(sec, ctx, "f1", [r for b, _, r in pts if b == 20])
    for b in fracs:
        mus = [mu for bb, mu, _ in pts if bb == b]
        s = [r.s for bb, _, r in pts if bb == b]
        ok = [r.status_text() for bb, _, r in pts if bb == b and r.summary and "failure" in r.get("stop_reason", default="")]
        set_runs = [r for bb, _, r in pts if bb == b and r.summary]
        if set_runs and len(ok) == len(set_runs):
            t = [r.get("simulated_time_s") for r in set_runs]
            e33 = [r.res("axial_strain") for r in set_runs]
            sec.text(f"{b} % removed: every member ended at a failure stop (runaway creep, or the platens "
                     f"closer than one ball), after {fmt(min(t))}-{fmt(max(t))} s of creep with the axial strain "
                     f"at {nums(e33)}: s there is measured over the runaway, not a creep dilation to rank "
                     "against friction.")
        rho = spearman(mus, s)
        if set_runs and not ok and usable(rho) and rho <= 0:
            e33 = [r.res("axial_strain") for r in set_runs]
            z = [r.coordination for r in set_runs]
            sec.text(f"{b} % removed: every member reached its end time; s falls as mu rises, with the "
                     f"axial strain at {nums(e33)} and the sphere coordination at {nums(z)} for mu = "
                     f"{nums(mus)}. With less friction the contacts whose bonds were removed resist less "
                     "shear, which lowers the specimen's effective shear stiffness, and in this model a "
                     "lower shear stiffness gives the larger s (K4, E3 and E4 (c) above); that reading "
                     "is not tested by a separate run here.")
        sec.verdict("R2-F1", usable(rho) and rho > th("R2-F1", "rho_min"),
                    f"{b} % removed: s = {nums(s)} at mu = {nums(mus)}: rank correlation {fmt(rho)}"
                    + (f"; {len(ok)} of them stopped at failure" if ok else ""),
                    need=s, nc=not_comparable([r for bb, _, r in pts if bb == b]))
    v11 = next(iter(ctx.runs("V11")), None)
    judged = [r for b, _, r in pts if b == 20] + [v11]
    s20 = [r.s for b, mu, r in pts if b == 20 and usable(r.s)]
    if v11 is not None and usable(v11.s) and s20:
        sec.verdict("R1-F1", min(s20) > v11.s,
                    f"s with 20 % removed = {nums(s20)} (mu 0 / 0.5 / 1.0) against {fmt(v11.s)} for V11 with "
                    f"every bond", nc=not_comparable(judged))
    else:
        sec.verdict("R1-F1", None, "needs V11 and F1 at 20 %", nc=not_comparable(judged))
    return sec


def c1(ctx):
    sec = Section("C1", "two-ball clumps")
    runs = ctx.runs("C1")
    rows, frac = [], []
    for r in runs:
        b = int(r.name.split("bonds")[1])
        cl = lambda k: r.get("clumps", k)  # noqa: E731
        rows.append([b, cl("count"), cl("balls"), cl("clump_coordination_number"), cl("ball_coordination_number"),
                     r.get("preparation", "coordination_number"), cl("height_to_diameter"),
                     cl("unconverged_stages")] + creep_row(r)[2:])
        frac.append(b)
    sec.text(window_note("C1"))
    sec.table(["bonds removed (%)", "clumps", "balls", "coordination per clump", "per ball",
               "sphere pack before clumping", "H:D", "unconverged servo stages"] + CREEP_HEAD[2:], rows)
    spheres = {0: ctx.first("V11"), 20: ctx.member("F1", "f1_bonds20_mu05"),
               50: ctx.member("F1", "f1_bonds50_mu05"), 100: ctx.member("F1", "f1_bonds100_mu05")}
    sec.fig(ctx.figs.series("c1_s.png", "C1: dilation gradient, clumps against spheres (mu 0.5)",
                            {"clumps": (frac, [r.s for r in runs]),
                             "spheres (V11, F1 mu 0.5)": (list(spheres), [r.s if r else float("nan")
                                                                          for r in spheres.values()])},
                            "bonds removed (%)", "s = dH/d|E| (-)", hline=0), "C1 s against bonds removed")
    creep_figs(sec, ctx, "c1", runs)
    r0 = next((r for r in runs if r.name == "c1_bonds0" and r.summary), None)
    if r0 is not None:
        zc, zs = r0.get("clumps", "clump_coordination_number"), r0.get("preparation", "coordination_number")
        sec.verdict("C1-C1", usable(zc, zs) and zc > zs,
                    f"c1_bonds0: {fmt(zc, 4)} contacts per clump against {fmt(zs, 4)} per sphere of the "
                    f"sphere pack it was made from", nc=not_comparable([r0], s=False))
    else:
        sec.verdict("C1-C1", None, "needs c1_bonds0")
    s = [r.s for r in runs]
    rho, got = spearman(frac, s), finite(s)
    sec.verdict("R1-C1", usable(rho) and rho > th("R1-C1", "rho_min") and len(got) >= 2 and got[-1] > got[0],
                f"clumps: s = {nums(s)} for {nums(frac)} % removed: rank correlation {fmt(rho)}", need=s,
                nc=not_comparable(runs))
    cmp = [(b, r.s, spheres[b].s) for b, r in zip(frac, runs) if b in (20, 50) and spheres.get(b)
           and usable(r.s, spheres[b].s)]
    judged = [r for b, r in zip(frac, runs) if b in (20, 50)] + [spheres[20], spheres[50]]
    sec.verdict("C2-C1", (all(a > b for _, a, b in cmp) if cmp else None),
                "; ".join(f"{b} % removed: s = {fmt(a)} clumps against {fmt(c)} spheres" for b, a, c in cmp),
                need=[x for c in cmp for x in c[1:]], nc=not_comparable(judged))
    return sec


SECTIONS = [t1, t2, f1, f2, c1]
