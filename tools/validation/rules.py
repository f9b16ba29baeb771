"""The verdict rules of the validation report, fixed before the runs (issue 32, item 5).

Every SPEC 10 behaviour (and the SPEC 8 mean-field remark M1) is judged by the rules below:
per rule its behaviour, the experiment(s), the quantity it judges, the window that quantity
is read in (WINDOWS, SPEC 11), the threshold(s) and the one-sentence rule. The sec_*.py
modules read every threshold from here (`th`); none is written there. A rule's verdict is
one of: holds, does not hold, not comparable (a judged member collapsed, lost its gauges or
did not reach its window: its value is not the study's quantity and is never used) and
undecided (numbers missing). `change` says how the rule differs from the report before
issue 32 (None: unchanged); the report states it where a verdict changed.
"""
from dataclasses import dataclass, field

# Where a member's dilation gradient s is read (SPEC 8 Eq. 6.2, SPEC 11); fractions of |E|.
WINDOWS = {
    "E6-8": dict(lo=0.06, hi=0.08,
                 text="least-squares slope of H against |E| over |E| in [6 %, 8 %] (SPEC 11, chapter 8)"),
    "peak": dict(text="the largest local s(|E|) of the comparable rows and the |E| where it occurs (SPEC 11, V7)"),
    "to4": dict(hi=0.04, text="steady slope dH/d|E| from where H has turned positive up to |E| = 4 % "
                              "(SPEC 11, V8); the run must reach |E| = 4 %"),
    "steady": dict(text="steady-state slope dH/d|E| (Eq. 6.2) from the first row after which H stays "
                        "> 0 to the end of the comparable rows; where H never turns positive, the slope "
                        "over the second half of the comparable |E| range, flagged as contraction"),
    "none": dict(text="not a rule quantity: s over the elastic record, reported only"),
}

# The window each experiment's s is read in (SPEC 11).
EXPERIMENT_WINDOW = {"F1": "E6-8", "F2": "E6-8", "C1": "E6-8", "V7": "peak", "V8": "to4",
                     **{e: "steady" for e in ("V1", "V2", "V3", "V4", "V5", "V6", "V9", "V10", "V11",
                                              "T1", "T2", "E4")},
                     "E1": "none", "E2": "none", "E3": "none"}


@dataclass(frozen=True)
class Rule:
    id: str
    behaviour: str           # core.BEHAVIOURS key
    experiments: tuple
    quantity: str
    window: str              # WINDOWS key the quantity is read in ("none": not s)
    th: dict                 # thresholds, by name
    text: str                # the rule in one sentence ({name} -> th[name])
    change: str | None = None
    extra: dict = field(default_factory=dict)

    def sentence(self):
        return self.text.format(**{k: pct(v) if k.endswith("_pct") else v for k, v in self.th.items()})


def pct(x):
    return f"{100 * x:g} %"


_R = [
    Rule("K1-E4", "K1", ("E4",), "s of (a), (b), (c) at Kc/Kt = 1", "steady", {"s_max": 0.0},
         "every s at Kc/Kt = 1 < {s_max} (contraction)", "new window"),
    Rule("K1-V5", "K1", ("V5",), "s at Kc/Kt = 1 (Table 6.2)", "steady", {"s_max": 0.0},
         "s < {s_max} (contraction)", "new window"),
    Rule("K2-E4", "K2", ("E4",), "s against Kc/Kt, series (a) and (b)", "steady", {"rho_min": 0.9, "s_last_min": 0.0},
         "rank correlation of s with Kc/Kt >= {rho_min} and s at the highest ratio > {s_last_min}", "new window"),
    Rule("K2-V5", "K2", ("V5",), "s against Kc/Kt", "steady", {"rho_min": 0.9},
         "rank correlation of s with Kc/Kt >= {rho_min}", "new window"),
    Rule("K2-V8", "K2", ("V8",), "s against Kc/Kt = 1/FT", "to4", {"rho_min": 0.9},
         "rank correlation of s with 1/FT >= {rho_min}", "new window"),
    Rule("K3-E4", "K3", ("E4",), "gain of s per decade of Kc/Kt, (a) and (b)", "steady", {},
         "gain over the last interval < gain over the first", "new window"),
    Rule("K3-V8", "K3", ("V8",), "gain of s per decade of 1/FT", "to4", {},
         "gain over the last interval < gain over the first", "new window"),
    Rule("K4-E4ab", "K4", ("E4",), "s(b, Ks = Kt) - s(a, Ks = Kc) at Kc/Kt > 1", "steady", {"gain_min": 0.0},
         "the difference > {gain_min} at every ratio", "new window"),
    Rule("K4-E4c", "K4", ("E4",), "s of (c) against Kc/Ks", "steady", {"rho_min": 0.9},
         "rank correlation of s with Kc/Ks >= {rho_min}", "new window"),
    Rule("P1-E3", "P1", ("E3",), "nu at each Ks/Kn over the Ks levels", "none",
         {"spread_max": 0.02, "change_min": 0.1},
         "at each Ks/Kn nu differs across the Ks levels by at most {spread_max} while it changes by at "
         "least {change_min} over Ks/Kn"),
    Rule("P2-E3", "P2", ("E3",), "exponents of the fit K ~ Kn^a Ks^b", "none", {"a_tol": 0.1, "b_max": 0.1},
         "|a - 1| <= {a_tol} and |b| <= {b_max}"),
    # Section 5.3 of the study calls the moduli converged within 2 %. nu takes the same relative
    # 2 %: the radial gauges of thickness 0.8 measure to about 1 % (SPEC 8), so 2 % can be resolved,
    # and an absolute 0.02 would be 10 % of nu = 0.2, five times looser than the study.
    Rule("P3-E1", "P3", ("E1",), "spread of E and of nu over the three largest specimens", "none",
         {"e_spread_max_pct": 0.02, "nu_spread_max_pct": 0.02, "min_balls": 3000, "n_largest": 3},
         "over the {n_largest} largest specimens of at least {min_balls} balls, (max - min) / mean <= "
         "{e_spread_max_pct} for E and <= {nu_spread_max_pct} for nu (study, section 5.3)",
         "tightened: 10 % -> 2 % for E, 0.02 absolute -> 2 % relative for nu"),
    Rule("B1-creep", "B1", ("V1", "V6", "V11"), "|axial strain| and its rate over parts of the record", "none",
         {"inst_min_pct": 0.10, "early_over_late_min": 1.5, "steady_tol_pct": 0.30},
         "|axial strain| at 2 % of the record >= {inst_min_pct} of the final (instantaneous); rate over "
         "2-10 % of the record >= {early_over_late_min} x the rate over the last quarter (delayed "
         "elastic); last-quarter rate > 0 and within {steady_tol_pct} of the third-quarter rate (steady)"),
    Rule("D1-V9", "D1", ("V9",), "spread of s over the deviator levels", "steady", {"spread_max_pct": 0.10},
         "(max - min) / |mean| of s <= {spread_max_pct}, every s read where H > 0",
         "tightened: s read where H > 0 (a member without H > 0 is not comparable)",
         extra={"needs_positive_H": True}),
    Rule("D4-T2", "D4", ("T2",), "spread of s over q at eta = 0.6", "steady", {"spread_max_pct": 0.10},
         "(max - min) / |mean| of s <= {spread_max_pct}, every s read where H > 0 (the rule of D1)",
         "new rule", extra={"needs_positive_H": True}),
    Rule("D2-T1", "D2", ("T1",), "mean s over seeds against eta", "steady", {},
         "mean s falls at every step of eta", "new window"),
    Rule("D2-F2", "D2", ("F2",), "mean s over seeds against eta", "E6-8", {},
         "mean s falls at every step of eta", "new window"),
    Rule("D3-eta", "D3", ("T1", "F2"), "mean sphere coordination against eta (P rising, q fixed)", "none", {},
         "the coordination rises at every step"),
    Rule("D3-T2", "D3", ("T2",), "sphere coordination against q (P = q (0.6 - 1/3))", "none", {},
         "the coordination rises at every step"),
    Rule("R1-V3", "R1", ("V3", "V1"), "s against bonds removed (0 %: V1)", "steady", {"rho_min": 0.0},
         "rank correlation of s with the bonds removed > {rho_min} and s at the most removed > s with every bond",
         "new window"),
    Rule("R1-V3-slope", "R1", ("V3", "V1"), "slope -de11/de33 of the comparable rows against bonds removed",
         "none", {"rho_min": 0.0},
         "rank correlation of -de11/de33 with the bonds removed > {rho_min} and the slope at the most removed "
         "> the slope with every bond", "new rule"),
    Rule("R1-F1", "R1", ("F1", "V11"), "s of F1 with 20 % removed against V11 (every bond)", "E6-8", {},
         "every s with 20 % removed > s of V11 (V11 read at its own window)", "new window"),
    Rule("R1-F2", "R1", ("F2", "T1"), "mean s of F2 minus mean s of T1 at each eta", "E6-8", {"gain_min": 0.0},
         "the difference > {gain_min} at every eta (T1 read at its own window; F2 also differs in size)",
         "new window"),
    Rule("R1-C1", "R1", ("C1",), "s of the clump specimens against bonds removed", "E6-8", {"rho_min": 0.0},
         "rank correlation of s with the bonds removed > {rho_min} and s at the most removed > s with every bond",
         "new rule"),
    Rule("R2-F1", "R2", ("F1",), "s against mu at each fraction removed", "E6-8", {"rho_min": 0.0},
         "rank correlation of s with mu > {rho_min}", "new window"),
    Rule("C1-C1", "C1", ("C1",), "coordination per clump against per sphere of the sphere pack", "none", {},
         "clumps higher"),
    Rule("C2-C1", "C2", ("C1", "F1"), "s of clumps against spheres (F1, mu 0.5) at 20 % and 50 % removed",
         "E6-8", {}, "clumps higher at 20 % and at 50 % removed", "new window"),
    Rule("S1-V2", "S1", ("V2",), "rel. L2 error of e33(t) against the unscaled run; speed-up", "none",
         {"err_max_pct": 0.01, "skip_pct": 0.10, "speedup_min": 10},
         "at every scale of V2 (SPEC 9: 10 ... 1e5) the rel. L2 error of e33(t) after the first {skip_pct} "
         "of the record <= {err_max_pct}, and the speed-up at the largest scale >= {speedup_min}",
         "tightened: every scale (the 1e5 member included)"),
    Rule("M1-MF", "M1", ("E3",), "K / mean-field K over the E3 members", "none", {"lo": 0.75, "hi": 1.0},
         "every member in [{lo}, {hi}) (slightly below the line)"),
    # V4 (section 6.5): the failure point is the first row, after the first 10 % of the record,
    # whose axial strain rate exceeds rate_ratio x the slowest rate before it (the engine's
    # run.failure_rate_ratio reading); without one the record is one runaway: not comparable.
    Rule("P4-V4", "P4", ("V4",), "broken bonds against |axial strain| up to the failure point", "none",
         {"rate_ratio": 10, "loading_frac_max_pct": 0.02, "early_share_max_pct": 0.5, "span_min_pct": 0.3},
         "a failure point exists (axial strain rate > {rate_ratio} x the slowest before it); at most "
         "{loading_frac_max_pct} of the bonds made are broken at a tenth of the failure strain, at most "
         "{early_share_max_pct} of the bonds broken by failure broke by then, and the broken bonds grow "
         "from 10 % to 90 % of their number at failure over at least {span_min_pct} of the failure strain",
         "new rule"),
]

RULES = {r.id: r for r in _R}

# Verdicts of the report before issue 32 that no rule gives any more, and why.
REMOVED = {
    "K4-E3": "E1/E3 s is not a rule quantity (SPEC 11 names no window for the 0.5 % elastic record, "
             "where s follows from nu alone)",
}


def th(rule_id, name):
    return RULES[rule_id].th[name]


def window_of(exp):
    return EXPERIMENT_WINDOW.get(exp, "steady")
