"""The validation study: every SPEC 9 experiment as specimens and members (perf/validate).

A member is one `dem run` of a configs/experiments scene, from a prepared specimen
(`dem prepare` once per specimen, `dem run --specimen` for every member that shares it; C1
builds its clump specimen in each run, `dem prepare` refuses clumps). `est_s` is the wall
time of the full-size job on one core with the other one busy, from the runs of
perf/results/experiment-log.md (prepare and run separated where it gives both) or, for the F2
and C1 runs that creep to 10 % axial strain, from the measured F2 run; it orders the
job queue (longest first) and gives the full tier's estimate (`perf/validate --plan`).

Tiers: `full` = the scenes as they are; `quick` = full minus the ensembles' extra seeds and
the 12000-ball E1 member; `smoke` = every experiment shrunk (pack.scale, shorter
run.time/run.max_axial_strain, fewer members, two seeds) to test the pipeline.
"""
from dataclasses import dataclass, field

CONFIGS = "configs/experiments"


@dataclass
class Specimen:
    key: str                 # folder name under OUT/specimens/
    scene: str               # scene file stem, prepared by `dem prepare`
    est_s: float             # full-size prepare wall time (s)
    kind: str = "V"          # E (stiff elastic), V (uniaxial creep), T (triaxial): smoke sets
    seed: int = 1            # packing and bond seed (run.seed, bonds.seed)


@dataclass
class Member:
    name: str                # run directory OUT/<experiment>/<name>/
    scene: str               # scene file stem
    specimen: str | None     # Specimen.key, None: the run builds its own (C1)
    est_s: float             # full-size run wall time (s)
    seed: int = 1


@dataclass
class Experiment:
    id: str
    title: str
    members: list
    smoke_members: list | None = None   # member names kept by the smoke tier (None: all)
    smoke_run_sets: list = field(default_factory=list)  # run-only --set of the smoke tier
    seeds: list | None = None           # ensemble (issue 8, item 4): seeds of every member


def seeded(stem, seed):
    return stem if seed == 1 else f"{stem}_seed{seed}"


SPECIMENS = {}


def spec(key, scene, est_s, kind="V", seed=1):
    key = seeded(key, seed)
    SPECIMENS.setdefault(key, Specimen(key, scene, est_s, kind, seed))
    return key


E1_SIZES = [("e1_n300", 60, 13), ("e1_n1000", 127, 10), ("e1_n3000", 620, 30),
            ("e1_n4500", 743, 14), ("e1_n6000", 1138, 15), ("e1_n12000", 3275, 60)]
E3 = [(ks, r) for ks in ("05", "5", "50") for r in ("01", "02", "04", "06", "08", "10")]
E3_EST = dict(zip(E3, [18, 14, 10, 9, 7, 7, 38, 28, 23, 21, 19, 17, 126, 114, 71, 38, 43, 47]))
E4_RATIOS = ["1", "5", "20", "50", "100", "200"]
V2_SCALES = [("1e0", 666), ("1e1", 210), ("1e2", 67), ("1e3", 33), ("1e4", 7), ("1e5", 4)]
ETAS = ["033", "06", "08"]
SEEDS = [1, 2, 3]


def m(name, specimen, est_s, seed=1):
    return Member(seeded(name, seed), name, specimen, est_s, seed)


def _experiments():
    v1 = spec("v1_burgers_creep", "v1_burgers_creep", 163)
    v6 = spec("v6_modified_burgers", "v6_modified_burgers", 182)
    creep = ["run.time=4"]
    weak = creep
    ex = [
        Experiment("E1", "elastic uniaxial compression, size effect",
                   [m(s, spec(s, s, p, "E"), r) for s, p, r in E1_SIZES],
                   smoke_members=["e1_n300", "e1_n1000", "e1_n3000"]),
        Experiment("E2", "loading rate (top against bottom platen stress at 5 %)",
                   [m(f"e2_v{v}", spec("e1_n4500", "e1_n4500", 743, "E"), t)
                    for v, t in [("005", 318), ("01", 115), ("05", 23), ("1", 12), ("5", 4)]]),
        Experiment("E3", "stiffness sweep (moduli against Ks/Kn, mean-field bulk modulus)",
                   [m(f"e3_ks{ks}_r{r}", spec("e1_n6000", "e1_n6000", 1138, "E"), E3_EST[ks, r])
                    for ks, r in E3]),
        Experiment("E4", "Kc/Kt and dilation",
                   [m(f"e4{v}_ratio{r}", spec("e1_n1000", "e1_n1000", 127, "E"), 6)
                    for v in "abc" for r in E4_RATIOS]),
        Experiment("V1", "Burgers creep (Table 6.1)", [m("v1_burgers_creep", v1, 94)],
                   smoke_run_sets=creep),
        Experiment("V2", "density scaling", [m(f"v2_density_{d}", v1, t) for d, t in V2_SCALES],
                   smoke_members=["v2_density_1e0", "v2_density_1e2", "v2_density_1e4"],
                   smoke_run_sets=["run.time=0.1"]),
        Experiment("V3", "missing bonds", [m(f"v3_missing{p}", v1, 75)
                                           for p in ("05", "10", "15", "20", "25")],
                   smoke_members=["v3_missing05", "v3_missing15", "v3_missing25"],
                   smoke_run_sets=creep),
        Experiment("V4", "progressive bond breakage",
                   [m("v4_breakage", spec("v4_breakage", "v4_breakage", 280), 20)],
                   smoke_run_sets=creep),
        Experiment("V5", "default Burgers, Kc/Kt (Table 6.2)",
                   [m(f"v5_kckt{r}", v1, 80) for r in ("1", "2", "5", "10", "20", "50", "100")],
                   smoke_members=["v5_kckt1", "v5_kckt10", "v5_kckt100"], smoke_run_sets=creep),
        Experiment("V6", "modified Burgers (Table 6.3)", [m("v6_modified_burgers", v6, 94)],
                   smoke_run_sets=creep),
        Experiment("V7", "long creep", [m("v7_long_creep", v6, 913)],
                   smoke_run_sets=["run.time=100"]),
        Experiment("V8", "tension factor FT (Table 6.4)",
                   [m(f"v8_ft{f}", v6, t) for f, t in
                    [("1", 327), ("2", 350), ("5", 284), ("10", 244), ("20", 244), ("50", 252),
                     ("100", 169)]],
                   smoke_members=["v8_ft1", "v8_ft10", "v8_ft100"], smoke_run_sets=["run.time=40"]),
        Experiment("V9", "deviator level (uniaxial)",
                   [m(f"v9_q{q}", v6, 80) for q in ("400", "550", "700", "850", "1000")],
                   smoke_members=["v9_q400", "v9_q700", "v9_q1000"], smoke_run_sets=creep),
        Experiment("V10", "film geometry factor", [m("v10_film", v6, 121), m("v10_no_film", v6, 79)],
                   smoke_run_sets=creep),
        Experiment("V11", "calibrated uniaxial creep (Table 6.5), 1000 and 6000 sizes",
                   [m("v11_calibrated_uniaxial", spec("v11", "v11_calibrated_uniaxial", 67, seed=s),
                      87, s) for s in SEEDS]
                   + [m("v11_n6000", spec("v11_n6000", "v11_n6000", 1024), 650)],
                   smoke_run_sets=creep, seeds=SEEDS),
        Experiment("T1", "triaxial stress ratio (Table 7.1)",
                   [m(f"t1_eta{e}", spec(f"t1_eta{e}", f"t1_eta{e}", 150, "T", s), 140, s)
                    for e in ETAS for s in SEEDS],
                   smoke_run_sets=creep, seeds=SEEDS),
        Experiment("T2", "triaxial deviator level (eta 0.6)",
                   [m(f"t2_q{q}", spec("t1_eta06", "t1_eta06", 150, "T") if q == "400"
                      else spec(f"t2_q{q}", f"t2_q{q}", 150, "T"), 170)
                    for q in ("100", "200", "400", "600", "800")],
                   smoke_members=["t2_q100", "t2_q400", "t2_q800"], smoke_run_sets=creep),
        Experiment("F1", "friction at unbonded contacts (Table 8.1)",
                   [m(f"f1_bonds{b}_mu{u}", spec("v11", "v11_calibrated_uniaxial", 67), t)
                    for b, t in (("20", 160), ("50", 30)) for u in ("0", "05", "10")]
                   + [m(f"f1_bonds100_mu{u}", spec("f1_bonds100", "f1_bonds100_mu05", 90, "T"), 130)
                      for u in ("0", "05", "10")],
                   smoke_run_sets=weak),
        # F2 runs on a free core (engine 174eed8, about 2,150 steps/s): eta 0.333 1,453 s
        # measured (3.2 M steps to 10 % axial strain); eta 0.6 reached |E| = 8.5 % at 716 / 702 s
        # of creep (seeds 1, 2: 14.9 / 15.2 M steps, about 7,500 s on a free core); eta 0.8
        # creeps slower (6.7e-5 axial strain per second at 80 s against 9e-5 at 140 s for 0.6):
        # about 1.4 x eta 0.6.
        Experiment("F2", "calibrated dilation (6000 size, 20 % bonds removed, mu 0.7)",
                   [m(f"f2_eta{e}", spec(f"f2_eta{e}", f"f2_eta{e}", 880, "T", s),
                      {"033": 1460, "06": 7500, "08": 10500}[e], s)
                    for e in ETAS for s in SEEDS],
                   smoke_run_sets=weak, seeds=SEEDS),
        # C1 runs (engine d0e8e97): preparation and clumps about 10 min; then creep to |E| =
        # 8.5 %, about 400 s at dt 2.8e-5 s (c1_bonds0: |E| 2 % at 50 s, 2.4e-4 1/s and
        # slowing), 14 M steps of 1,876 balls at 1,930 steps/s as one of three jobs on two
        # cores (about 2,900 on a free core): about 5,500 s (a member that fails stops sooner).
        Experiment("C1", "two-ball clumps, bonds removed",
                   [m(f"c1_bonds{b}", None, t) for b, t in
                    (("0", 5500), ("20", 5500), ("50", 5500), ("100", 5500))],
                   smoke_run_sets=weak + ["clumps.max_stage_steps=20000"]),
    ]
    return ex


EXPERIMENTS = _experiments()
BY_ID = {e.id: e for e in EXPERIMENTS}

# Smoke tier: specimen size factors (pack.scale, cube = ball-count factor) to about
# 100-400 balls, and preparation limits that small packs meet quickly. E specimens get
# more radius reductions: at contact-level stiffness the 219-ball e1_n6000 pack needs 110
# to relax its isotropic stress to 100 Pa (the default 60 stopped it at 31 kPa, so the
# smoke tier had no E3).
SMOKE_SCALE = {"e1_n300": 0.7, "e1_n1000": 0.6, "e1_n3000": 0.5, "e1_n4500": 0.36,
               "e1_n6000": 0.33, "e1_n12000": 0.25, "v11_n6000": 0.35, "v4_breakage": 0.55,
               "t1": 0.55, "t2": 0.55, "f1_bonds100": 0.6, "f2": 0.35, "c1": 0.55}
SMOKE_PREPARE = {"E": ["prepare.equilibrium_ratio=1e-3", "prepare.max_loose_fraction=0.05",
                       "prepare.max_enlarge_rounds=40", "prepare.max_reductions=200"],
                 "V": ["prepare.max_loose_fraction=0.05", "prepare.max_enlarge_rounds=40"],
                 "T": ["prepare.max_loose_fraction=0.05", "prepare.max_enlarge_rounds=40"]}
SMOKE_SEEDS = [1, 2]
QUICK_DROP = {"e1_n12000"}


def smoke_scale(stem):
    for prefix, s in SMOKE_SCALE.items():
        if stem == prefix or (len(prefix) <= 3 and stem.startswith(prefix)):
            return s
    return 0.6


def seed_sets(seed):
    return [] if seed == 1 else [f"run.seed={seed}", f"bonds.seed={seed}"]


def specimen_sets(sp, tier):
    """--set of one specimen's `dem prepare` (and of every run from it)."""
    sets = seed_sets(sp.seed)
    if tier == "smoke":
        sets += [f"pack.scale={smoke_scale(sp.key.split('_seed')[0])}"] + SMOKE_PREPARE[sp.kind]
    return sets


# run.max_strain_rate judges the loading ramp too, whose strain rate grows as the smoke
# specimens shrink (servo speed / height): off in the smoke tier (V3, F1, F2, C1 set it); the
# runaway-creep and collapse stops remain.
SMOKE_RUN = ["run.max_strain_rate=0"]


def member_sets(exp, mem, tier):
    if mem.specimen is not None:
        sets = specimen_sets(SPECIMENS[mem.specimen], tier)
    else:   # C1: the run packs, prepares and clumps
        sets = seed_sets(mem.seed)
        if tier == "smoke":
            sets += [f"pack.scale={smoke_scale(mem.scene)}"] + SMOKE_PREPARE["V"]
    return sets + (exp.smoke_run_sets + SMOKE_RUN if tier == "smoke" else [])


def selected_members(exp, tier):
    out = []
    for mem in exp.members:
        if tier == "smoke":
            if exp.smoke_members is not None and mem.scene not in exp.smoke_members:
                continue
            if exp.seeds and mem.seed not in SMOKE_SEEDS:
                continue
        if tier == "quick" and (mem.seed != 1 or mem.scene in QUICK_DROP):
            continue
        out.append(mem)
    return out
