"""Writes the validation report (docs/validation.md, issue 8) from the results store alone
(store.py: its manifest and the stored summaries and history columns): per experiment the
scenes, figures, a table of headline numbers, the wall time and the SPEC 10 verdicts; a
summary of every verdict at the top. A partial study reads "not run yet" where no job of an
experiment is in the store, "stale" where the stored job's scene changed since (store.split)."""
import os
import re
import subprocess
from datetime import datetime, timezone

from . import changes, sec_creep, sec_elastic, sec_triaxial, store, studies, windows
from .core import BEHAVIOURS, cell, word
from .rules import EXPERIMENT_WINDOW, WINDOWS
from .data import Run, fmt
from .plots import Figures
from .runner import build_jobs, estimate

SECTIONS = sec_elastic.SECTIONS + sec_creep.SECTIONS + sec_triaxial.SECTIONS
NEEDS = {"MF": ("E1", "E3")}   # sections that read other experiments' runs


class Ctx:
    def __init__(self, store_dir, manifest, entries, jobs, figs, stale=()):
        self.store, self.manifest, self.entries, self.jobs, self.figs = store_dir, manifest, entries, jobs, figs
        self.stale = set(stale)   # stored, but from a scene that changed since: not used
        self.done, self._runs = {}, {}

    def runs(self, exp):
        if exp not in self._runs:
            names = [j["member"] for j in self.jobs.values() if j["kind"] == "run" and j["experiment"] == exp]
            self._runs[exp] = [Run(self.store, exp, n, self.entries.get(f"run:{exp}/{n}"),
                                   f"run:{exp}/{n}" in self.stale) for n in names]
        return self._runs[exp]

    def member(self, exp, name):
        return next((r for r in self.runs(exp) if r.name == name), None)

    def first(self, exp):
        return next(iter(self.runs(exp)), None)

    def progress(self, exp):
        """(jobs done, jobs) of an experiment, its specimens included."""
        js = [j for j, job in self.jobs.items() if job["experiment"] == exp]
        return sum(store.done(self.entries.get(j), self.jobs[j]) for j in js), len(js)

    def n_stale(self, exp):
        return sum(job["experiment"] == exp for j, job in self.jobs.items() if j in self.stale)


def hours(s):
    return f"{s:.0f} s ({s / 3600:.2f} h)" if s is not None else "-"


def scenes_text(ctx, exp_id, tier):
    """The scenes, specimens and --set overrides of one experiment's jobs."""
    runs = [j for j in ctx.jobs.values() if j["kind"] == "run" and j["experiment"] == exp_id]
    scenes = sorted({j["scene"] for j in runs})
    specs = sorted({j["specimen"] for j in runs if j["specimen"]})
    sp_txt = []
    for k in specs:
        r = Run(ctx.store, "specimens", k, ctx.entries.get(f"prepare:{k}"))
        sp_txt.append(f"`{k}` ({fmt(r.get('n_particles'))} balls, from `{studies.SPECIMENS[k].scene}.toml`)")
    sets = sorted({s for j in runs for s in j["cmd"][j["cmd"].index("run") + 1:] if "=" in s})
    line = f"Scenes (`{studies.CONFIGS}/*.toml`): " + ", ".join(f"`{s}`" for s in scenes) + ". "
    line += ("Specimens (`dem prepare` once, `dem run --specimen`): " + ", ".join(sp_txt) + ". "
             if sp_txt else "Each run builds its own specimen (clumps cannot be stored). ")
    if sets:
        line += "Overrides: " + ", ".join(f"`--set {s}`" for s in sets) + "."
    return line


def wall_of(ctx, exp_id):
    """Sum of the stored wall times of an experiment's jobs (a specimen's last preparation)."""
    return sum(e.get("wall_s") or 0 for j, e in ctx.entries.items() if ctx.jobs[j]["experiment"] == exp_id)


def cores_of(ctx, exp_id):
    """How the experiment's stored jobs used the cores: "one thread each", or which jobs ran on
    more threads (--threads T in their stored command)."""
    multi = sorted((j, int(m.group(1))) for j, e in ctx.entries.items() if ctx.jobs[j]["experiment"] == exp_id
                   for m in [store.THREADS.search(e.get("cmd") or "")] if m and m.group(1) != "1")
    if not multi:
        return "one thread each"
    return "one thread each, except " + ", ".join(f"`{j}` on {t} threads" for j, t in multi)


def progress(ctx, sec):
    done, n = (sum(x) for x in zip(*[ctx.progress(e) for e in NEEDS.get(sec.id, (sec.id,))]))
    return done, n


def unran(ctx, sec):
    """The verdict cell of a section with no current job."""
    return "stale (scene changed)" if any(ctx.n_stale(e) for e in NEEDS.get(sec.id, (sec.id,))) else "not run yet"


def stopped_text(s):
    """The jobs a session stopped before they ended (runs go on from their checkpoints)."""
    n = s.get("jobs_stopped", 0)
    return f"{n} stopped before the end (a run goes on from its checkpoint), " if n else ""


def session_lines(sessions):
    out = []
    for i, s in enumerate(sessions, 1):
        stop = f"; {s['stopped']}" if s.get("stopped") not in (None, "complete") else ""
        stop += f" ({s['note']})" if s.get("note") else ""
        threads = f", {s['threads']} threads each" if s.get("threads", 1) != 1 else ""
        out.append(f"  - session {i}: {s.get('started', '-')} to {s.get('ended', '-')}, {hours(s.get('wall_s'))}, "
                   f"{s.get('jobs_run', 0)} jobs ({s.get('parallel', 2)} at a time{threads}), "
                   + stopped_text(s) +
                   f"engine `{s.get('engine_version', 'unknown')}`{stop}: `{s.get('command', '-')}`")
    return out


def header(ctx, tier, store_dir):
    m, jobs, entries = ctx.manifest, ctx.jobs, ctx.entries
    sessions = m.get("sessions", [])
    n_done = sum(store.done(e, jobs[j]) for j, e in entries.items())
    n_failed = len(entries) - n_done
    n_stale = len(ctx.stale)
    again = [w for e in entries.values() for w in e.get("earlier_wall_s", []) if w]
    versions = {}
    for e in entries.values():
        versions[e.get("engine_version", "unknown")] = versions.get(e.get("engine_version", "unknown"), 0) + 1
    partial = n_done < len(jobs)
    lines = [f"# Validation of the SPEC 9 experiments ({tier} tier)", "",
             "Generated by `perf/validate` (tools/validation/) from the committed results store; do not edit by hand.",
             "", "```bash", f"perf/validate --tier {tier}" + (" --max-hours H   # continues the study" if partial else ""),
             f"perf/validate --tier {tier} --report-only   # this report, from the store alone", "```", "",
             f"- Jobs done: {n_done} of {len(jobs)} in the store ({n_failed} failed, {n_stale} stale, "
             f"{len(jobs) - n_done - n_failed - n_stale} not run yet)"
             + (": **the study is partial**; experiments without current stored jobs read \"not run yet\" or \"stale\"." if partial else "."),
             f"- Total wall time: {hours(m.get('total_wall_s', 0))}, the sum over {len(sessions)} session(s) on "
             "two cores, one-thread jobs (`OMP_WAIT_POLICY=passive`), two at a time, unless stated:"]
    stale_rule = ("- A stored job counts only while its scene is the one it ran: each store entry records the "
                  "fingerprint of its resolved scene (`extends` merged, its `--set` applied, a run's specimen "
                  "included; comments and formatting do not count), and an entry whose fingerprint differs "
                  "from the scene now reads \"stale: its scene changed since it was stored (not run again "
                  "yet)\"; its results are not used.")
    lines += session_lines(sessions) or ["  - no session yet"]
    lines += [f"- Specimen preparation may be repeated across sessions: specimens (`specimen.h5`) are not "
              f"stored, so a session whose runs need a specimen an earlier session prepared prepares it again. "
              f"Repeats so far: {len(again)} ({sum(again):.0f} s), counted in the session wall times; the "
              f"per-experiment wall times below count each specimen's last preparation.",
              "- Engine version (`dem info`): " + (", ".join(f"`{v}` ({n} jobs)" for v, n in versions.items()) or "-") + ".",
              f"- Results store: `{store_dir}` (committed; per job its `summary.json` and the history columns "
              f"the figures use, at most {store.MAX_ROWS} rows); report written "
              f"{datetime.now(timezone.utc):%Y-%m-%d %H:%M UTC}.",
              f"- Tier `{tier}`: " + TIER_TEXT[tier], stale_rule,
              "- Full tier estimate: {:.1f} core-h, about {:.1f} h on two cores (`perf/validate --plan`, from the "
              "estimates of tools/validation/studies.py).".format(*[x / 3600 for x in full_estimate()[1:]]),
              "- Experiments estimated above 2 h on two cores (half their core-hours): "
              + (", ".join(f"{e} ({s / 7200:.1f} h)" for e, s in full_estimate()[0].items() if s > 14400) or "none")
              + "; every experiment of the full tier runs at the size its scene defines.", ""]
    return lines


def write(store_dir, out, jobs, tier, md_path, img_dir, fps=None):
    """The report of the whole tier (jobs) from store_dir; out: the run folder the jobs'
    commands name (it only normalises them, store.portable); fps: the jobs' scene
    fingerprints (default: of the scenes now, scenes.job_fingerprints)."""
    manifest = store.load(store_dir)
    md_dir = os.path.dirname(os.path.abspath(md_path))
    cur, stale = store.split(manifest, jobs, out, fps)
    ctx = Ctx(store_dir, manifest, cur, jobs, Figures(img_dir, md_dir), stale)
    sections = []
    for fn in SECTIONS:  # in order, each visible to the later ones (F2 compares with T1)
        sections.append(fn(ctx))
        ctx.done[sections[-1].id] = sections[-1]
    lines = header(ctx, tier, store_dir)
    lines += ["## SPEC 10 behaviours", "", rules_text(), "",
              "| behaviour | experiment | rule | verdict | decided by |", "|---|---|---|---|---|"]
    for key, text in BEHAVIOURS.items():
        for sec in sections:
            ran = progress(ctx, sec)[0] > 0
            for k, holds, rule, rule_id in sec.verdicts:
                if k == key:
                    lines.append(f"| {key} {text} | [{sec.id}](#{anchor(sec)}) | {rule_id} | "
                                 f"{word(holds) if ran else unran(ctx, sec)} | {cell(rule) if ran else '-'} |")
    lines += [""] + changes.lines(sections, store_dir, md_path,
                                      lambda sec: None if progress(ctx, sec)[0] > 0 else unran(ctx, sec)) + windows_text() + differences(md_dir)
    lines += ["## Wall time per experiment", "", "| experiment | jobs done | wall time, sum of its jobs (s) |",
              "|---|---|---|"]
    for sec in sections:
        if sec.id not in NEEDS:
            done, n = progress(ctx, sec)
            lines.append(f"| {sec.id} | {done} of {n} | {wall_of(ctx, sec.id):.0f} |")
    lines += ["", "Shared specimens count in the first experiment that needs them.", ""]
    for sec in sections:
        lines += [f"## {sec.id}: {sec.title}", ""]
        done, n = progress(ctx, sec)
        if sec.id not in NEEDS:
            lines += [scenes_text(ctx, sec.id, tier), ""]
        if not done:
            k = sum(ctx.n_stale(e) for e in NEEDS.get(sec.id, (sec.id,)))
            lines += [f"Not run yet: none of its {n} jobs is in the store." if not k else
                      f"Stale: none of its {n} jobs is in the store with its scene as it is now; {k} are "
                      f"stored from a scene that changed since (not run again yet).", ""]
            continue
        if sec.id not in NEEDS:
            lines += [f"Wall time: {wall_of(ctx, sec.id):.0f} s, the sum of its stored jobs' wall times "
                      f"({cores_of(ctx, sec.id)}); {done} of {n} jobs done.", ""]
        lines += sec.markdown()
    os.makedirs(md_dir, exist_ok=True)
    text = "\n".join(lines) + "\n"
    with open(md_path, "w") as f:
        f.write(text)
    used = {os.path.basename(p) for p in re.findall(r"\]\(([^)]+\.png)\)", text)}
    for name in os.listdir(img_dir):   # figures of sections that read "not run yet"
        if name.endswith(".png") and name not in used:
            os.remove(os.path.join(img_dir, name))


ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DIFFERENCES = os.path.join(ROOT, "validation", "differences.md")


def differences(md_dir):
    """validation/differences.md verbatim (the A/B evidence, issue 32 item 3), where it exists;
    its figure links, relative to docs/, rewritten relative to the report's folder md_dir."""
    if not os.path.isfile(DIFFERENCES):
        return []
    with open(DIFFERENCES) as f:
        body = f.read().strip()
    docs = os.path.join(ROOT, "docs")
    body = re.sub(r"(!\[[^]]*\]\()([^)]+)(\))",
                  lambda m: m.group(1) + os.path.relpath(os.path.join(docs, m.group(2)),
                                                         os.path.abspath(md_dir)) + m.group(3), body)
    return ["## Differences from the reference study, and why", "",
            "*(from `validation/differences.md`, included verbatim)*", "", body, ""]


def windows_text():
    """The windows s is read in and the comparable rows (rules.py, windows.py), as the report uses them."""
    by = {}
    for exp, w in EXPERIMENT_WINDOW.items():
        by.setdefault(w, []).append(exp)
    out = ["## Windows and comparable rows", "",
           "Where each experiment's dilation gradient s is read (SPEC 11; `tools/validation/rules.py`, "
           "`WINDOWS`), from its comparable rows (`tools/validation/windows.py`):", ""]
    out += [f"- {', '.join(exps)}: {WINDOWS[w]['text']}." for w, exps in by.items()]
    out += ["", f"Local dilation gradient s(|E|) (figures `*_local_s.png`): the least-squares slope of H on |E| "
            f"over the rows within +- {100 * windows.LOCAL_WIDTH / 2:g} % of |E| around each row (a "
            f"{100 * windows.LOCAL_WIDTH:g} % wide window; where fewer than {windows.LOCAL_MIN_ROWS} rows are that close, "
            f"the {windows.LOCAL_MIN_ROWS} rows centred on it). \"H stays > 0\" "
            f"needs at least {windows.LOCAL_MIN_ROWS} rows over {100 * windows.STEADY_MIN_SPAN:g} % of |E|; a fixed "
            f"window at least {windows.WINDOW_MIN_ROWS} comparable rows in it.", "",
            "Comparable rows: a member whose run stopped at the platen-collapse stop (\"the specimen "
            "collapsed\") is not comparable (the study's specimens do not collapse); rows from the first one "
            "where no radial gauge is in contact (`radial_gauges_in_contact` = 0, where the history has it) or "
            "where the radial strain reads exactly 0 again after non-zero rows are dropped; so are the rows of "
            f"a terminal burst: the last row intervals, after the first {100 * windows.SKIP_FRAC:g} % of the "
            f"rows, whose strain rate (the larger of |de33/dt| and |de11/dt|) each exceed "
            f"{windows.BURST_FACTOR:g} x the median rate, up to the end; a run that stopped at a failure-rate "
            "stop loses at least its last row. A member whose comparable rows do not reach its window is "
            "not comparable (\"ends at |E| = x %\"); its s is never used by a rule. The tables give "
            "the s at the window, the |E| range it was read over and the flag, and, for comparison only, "
            "the engine's own fit over the second half of the record (`results.dilation_gradient`).", ""]
    return out


def rules_commit():
    """The commit that last changed rules.py (the rules fixed before the runs), or why none."""
    here = os.path.dirname(os.path.abspath(__file__))
    try:
        out = subprocess.run(["git", "log", "-1", "--format=%h %cs", "--", "rules.py"], cwd=here,
                             capture_output=True, text=True, timeout=30)
        return out.stdout.strip() or "uncommitted"
    except (OSError, subprocess.SubprocessError):
        return "unknown (no git)"


def rules_text():
    return (f"Every verdict follows a rule of `tools/validation/rules.py` (commit {rules_commit()}: the "
            "rules and thresholds, fixed before the runs of issue 32), named in the rule column. A verdict "
            "reads holds, does not hold, not comparable (a judged member collapsed, lost its radial "
            "gauges or did not reach the window its value is read in: that value is never used) or "
            "undecided (numbers missing).")


def full_estimate():
    return estimate(build_jobs("full", [], "dem", "."), 2)


def anchor(sec):
    return f"{sec.id}: {sec.title}".lower().replace(" ", "-").translate({ord(c): None for c in ":(),./=%+'"})


TIER_TEXT = {
    "full": "every member of configs/experiments at the size its scene defines (tools/validation/studies.py).",
    "quick": "the full sizes without the ensembles' extra seeds and without the 12000-ball E1 member.",
    "smoke": "every experiment shrunk to test the pipeline (pack.scale 0.25-0.7, 4 s of creep, fewer members, "
             "two seeds): its numbers and verdicts say nothing about the physics.",
}
