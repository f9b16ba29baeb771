#!/usr/bin/env python3
"""Self-test of perf/validate's results store and report (no real `dem` needed).

Usage: selftest.py WORK_DIR   (the e2e test Validation.ReportFromSyntheticRuns runs it)

1. A synthetic store of the whole smoke tier (WORK_DIR/store: summary.json and
   history.csv.gz of the fields the report reads, random but complete) -> validation.md:
   every experiment has its section, every verdict is decided, every figure exists.
2. The same store with some experiments' jobs removed -> validation_partial.md: those read
   "not run yet", the top counts the jobs done.
3. The runner with a fake `dem` (V1: a specimen and a run): jobs go into a store, a second
   session skips them, a fresh run folder prepares the specimen again for a run still to do,
   --max-hours 0 starts nothing, --skip of a specimen drops the runs that need it; a run
   stopped at its checkpoint goes on in the next session (also when its scene changed in its
   length and stop keys only, given them with --set), not when its scene changed otherwise.
4. The windows and rules (selfcases.py): synthetic members with a known s inside each window
   and a different one outside it, and per new or tightened rule a case where it holds, one
   where it does not hold and one where a judged member is not comparable: a window read in
   the wrong place or a moved threshold fails here.
5. Scene fingerprints (scenes.py, store.split): with one V9 scene given another value (read
   through a patched reader, configs untouched) its stored member reads "stale" in the report
   and D1-V9 does not use it; with a comment and spacing only, no fingerprint changes and no
   member is stale; a run's fingerprint changes with its specimen's.
Exit status 0 when all holds, 1 with the failed checks printed.
"""
import json
import os
import re
import shutil
import sys
import zlib

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from validation import changes, data, report, rules, runner, scenes, selfcases, store, studies  # noqa: E402


def fake_run(path, rng):
    """A stored job: summary.json and history.csv.gz. Its creep record reaches |E| = 10 % with H
    turning positive (every window of rules.py is reached); V4 accelerates in its last rows (a
    failure point after progressive breakage)."""
    os.makedirs(path, exist_ok=True)
    cols = selfcases.history(0.10, [(0.0, -0.3), (0.005, rng.uniform(0.2, 1.5))], n=80, t_end=4.0, h0=0.0)
    t, e33, e11 = cols["time"], cols["axial_strain"], cols["radial_strain"]
    H, E = cols["volumetric_strain"], cols["distortional_strain"]
    broken = 3 * t
    if os.sep + "V4" + os.sep in path:
        for c in (e33, e11, H, E):
            c[72:] = c[71] + 40 * (c[72:] - c[71])
        broken = 300 * (np.abs(e33) / abs(e33[72])).clip(0, 1) ** 2
    z = rng.uniform(4.5, 6.0)
    sph = lambda: {"porosity": rng.uniform(0.35, 0.4), "coordination_number": z, "balls_inside": 30}  # noqa: E731
    kmf = rng.uniform(1e9, 3e9)
    res = {"axial_strain": e33[-1], "radial_strain": e11[-1], "volumetric_strain": H[-1],
           "distortional_strain": E[-1], "bonds_broken": 3, "bonds_intact": 400,
           "unbalanced_force_ratio": 1e-3, "sphere_lower": sph(), "sphere_upper": sph(),
           "dilation_gradient": {"slope": rng.uniform(-1, 2), "r2": 0.99},
           "moduli": {"young_Pa": rng.uniform(1e9, 2e9), "poisson": rng.uniform(0.1, 0.4),
                      "bulk_Pa": kmf * rng.uniform(0.8, 0.95), "mean_field_bulk_Pa": kmf,
                      "stress_fit": {"r2": 0.999}, "radial_fit": {"r2": 0.999}},
           "platen_stresses": {"top_Pa": 1.1e8, "bottom_Pa": 1.0e8, "relative_difference": 0.01,
                               "mean_relative_difference": rng.uniform(1e-4, 1e-1)},
           "triaxial": {"stress_ratio": 0.6, "deviator_stress_Pa": 4e5, "confining_stress_Pa": 1e5}}
    summary = {"status": "finished", "stop_reason": "run.time = 4 s reached", "n_particles": 200,
               "simulated_time_s": 4.0, "wall_time_s": rng.uniform(1, 10), "total_wall_time_s": 12.0,
               "n_steps": 1000, "timestep_s": 1e-4, "results": res,
               "preparation": {"coordination_number": z - 0.5},
               "contacts": {"bonds_made": 403},
               "clumps": {"count": 100, "balls": 200, "clump_coordination_number": z,
                          "ball_coordination_number": 3.0, "height_to_diameter": 2.0, "unconverged_stages": 0}}
    with open(os.path.join(path, "summary.json"), "w") as f:
        json.dump(summary, f)
    cols = {"time": t, "axial_strain": e33, "radial_strain": e11, "volumetric_strain": H,
            "distortional_strain": E, "coordination_number": z + 0 * t, "bonds/broken": broken,
            "walls/top/stress": -1e11 * e33, "radial_gauges_in_contact": 12 + 0 * t}
    for s in ("lower", "upper"):
        cols[f"spheres/{s}/porosity"] = 0.37 + 0.01 * t
        cols[f"spheres/{s}/coordination_number"] = z + 0.01 * t
    store.write_history(os.path.join(path, "history.csv.gz"), cols)


FAKE_DEM = """#!{python}
import json, os, sys
a = sys.argv[1:]
if a[0] == "info":
    sys.exit(print("asphalt-dem selftest"))
resume = "--resume" in a
out = a[a.index("--resume" if resume else "--out") + 1]
if resume and os.environ.get("FAKE_DEM_REFUSE_RESUME"):
    print("checkpoint.h5 is unreadable", file=sys.stderr)
    sys.exit(2)
os.makedirs(out, exist_ok=True)
with open(os.path.join(out, "argv.txt"), "a") as f:
    f.write(" ".join(a) + "\\n")
if a[0] == "prepare":
    open(os.path.join(out, "specimen.h5"), "w").close()
else:
    assert "--checkpoint-every" in a and (resume or os.path.isfile(a[a.index("--specimen") + 1]))
    assert not resume or os.path.isfile(os.path.join(out, "checkpoint.h5"))
    open(os.path.join(out, "checkpoint.h5"), "w").close()
    if os.environ.get("FAKE_DEM_STOP") and not resume:   # SIGTERM in the main stage
        sys.exit(143)
    import h5py, numpy
    with h5py.File(os.path.join(out, "history.h5"), "w") as h5:
        h5["time"] = numpy.linspace(0, 1, 3000)
        h5["axial_strain"] = -numpy.linspace(0, 1e-3, 3000)
json.dump({{"status": "finished" if a[0] == "run" else "prepared", "n_particles": 10,
           "total_wall_time_s": 7.0 if resume else 1.0}}, open(os.path.join(out, "summary.json"), "w"))
"""


def check_own_session():
    """Part 3: a job's session is scheduled at the runner's nice (autogroup, where the kernel
    has it and lets the runner set it): the group of a sleeping child started at nice 7 reads
    nice 7."""
    try:   # where the kernel has autogroup and lets this process set it (rewrite its value)
        with open("/proc/self/autogroup") as f:
            mine = f.read().split()[-1]
        with open("/proc/self/autogroup", "w") as f:
            f.write(mine)
    except (OSError, IndexError):
        return []
    proc = runner.own_session([sys.executable, "-c", "import time; time.sleep(30)"], 7)
    try:
        with open(f"/proc/{proc.pid}/autogroup") as f:
            group = f.read().strip()
    finally:
        proc.kill()
        proc.wait()
    return [] if group.endswith(" nice 7") else [f"a job's scheduling group reads {group!r}, not nice 7"]


def check_runner(work):
    """Part 3: sessions of the runner on V1 of the smoke tier with a fake dem."""
    dem = os.path.join(work, "fake_dem")
    with open(dem, "w") as f:
        f.write(FAKE_DEM.format(python=sys.executable))
    os.chmod(dem, 0o755)
    out, st = os.path.join(work, "runs"), os.path.join(work, "runner_store")
    jobs = runner.build_jobs("smoke", ["V1"], dem, out)
    session = lambda hours=None: runner.run_jobs(jobs, out, st, dem, 2, False, hours,  # noqa: E731
                                                 dict(tier="smoke", command="selftest"), lambda msg: None)
    fails = []
    if list(runner.without(jobs, ["prepare:v1_burgers_creep"])):
        fails.append("--skip of the V1 specimen kept the run that needs it")
    try:
        runner.without(jobs, ["run:V1/none"])
        fails.append("--skip of an unknown job was accepted")
    except ValueError:
        pass
    m = session()
    if sorted(m["jobs"]) != sorted(jobs) or any(e["rc"] != 0 for e in m["jobs"].values()):
        fails.append(f"session 1 stored {m['jobs']}")
    rows = store.read_history(os.path.join(st, "V1", "v1_burgers_creep", "history.csv.gz")).get("time", [])
    if len(rows) != store.MAX_ROWS or rows[-1] != 1.0:
        fails.append(f"stored history: {len(rows)} rows (3000 downsampled to {store.MAX_ROWS} expected)")
    if len(session()["sessions"]) != 1:
        fails.append("session 2 ran jobs the store holds")
    two = runner.build_jobs("smoke", ["V1"], dem, out, threads=2)   # bit-identical results
    if sorted(store.current(m, two, out)) != sorted(jobs) or "--threads 2" not in store.portable(two[sorted(two)[0]]["cmd"], out):
        fails.append("jobs with --threads 2 did not find the one-thread jobs the store holds")
    shutil.rmtree(out)   # a fresh clone: no specimen.h5; one run still to do
    m["jobs"].pop("run:V1/v1_burgers_creep")
    store.save(st, m)
    if len(session(0)["sessions"]) != 1:
        fails.append("--max-hours 0 started a job")
    m = session()
    prep = m["jobs"]["prepare:v1_burgers_creep"]
    if len(m["sessions"]) != 2 or "run:V1/v1_burgers_creep" not in m["jobs"] or len(prep.get("earlier_wall_s", [])) != 1:
        fails.append(f"session 3 did not prepare the specimen again for the run: {m}")
    return fails + check_resume(jobs, out, st, session)


def check_resume(jobs, out, st, session):
    """Part 3, go on: a session stopped in a run's main stage leaves its checkpoint, and the
    next one continues it with --resume (the marker names command and scene); a refused
    resume or a marker of another scene starts the run again."""
    run = "run:V1/v1_burgers_creep"
    job, fp = jobs[run], scenes.job_fingerprints(jobs)[run]
    fails = []

    def stopped_then(env=None, gone=None):
        m = store.load(st)
        m["jobs"].pop(run, None)
        store.save(st, m)
        os.environ["FAKE_DEM_STOP"] = "1"
        try:
            m = session()
        finally:
            del os.environ["FAKE_DEM_STOP"]
        if run in m["jobs"] or not runner.resumable(job, out, fp):
            fails.append("a run stopped at its checkpoint was stored, or not kept for --resume")
        if gone:   # a file the next session lacks
            os.remove(gone)
        os.environ.update(env or {})
        try:
            m = session()
        finally:
            for k in env or {}:
                del os.environ[k]
        with open(os.path.join(job["out"], "argv.txt")) as f:
            return m["jobs"].get(run, {}), f.read().splitlines()[-1]
    entry, argv = stopped_then()
    if entry.get("rc") != 0 or not entry.get("resumed") or entry.get("wall_s") != 7.0 or \
            "--resume" not in argv or os.path.exists(runner.marker_path(job)):
        fails.append(f"the stopped run did not go on from its checkpoint: {entry}, {argv}")
    entry, argv = stopped_then({"FAKE_DEM_REFUSE_RESUME": "1"})
    if entry.get("rc") != 0 or entry.get("resumed") or "--resume" in argv:
        fails.append(f"a refused resume did not start the run again: {entry}, {argv}")
    entry, argv = stopped_then({"FAKE_DEM_REFUSE_RESUME": "1"},
                               gone=os.path.join(jobs[job["needs"]]["out"], "specimen.h5"))
    if entry.get("rc") != 0 or "--resume" in argv:
        fails.append(f"a refused resume without its specimen did not prepare it again: {entry}, {argv}")
    m = store.load(st)
    m["jobs"].pop(run)
    store.save(st, m)
    os.makedirs(job["out"], exist_ok=True)
    open(os.path.join(job["out"], "checkpoint.h5"), "w").close()
    with open(runner.marker_path(job), "w") as f:
        json.dump(dict(cmd=store.portable(job["cmd"], out), scene_fp="another scene"), f)
    if runner.resumable(job, out, fp):
        fails.append("a checkpoint of another scene counts as resumable")
    # The same work with other length or stop keys goes on, given the keys of the scene now.
    work = scenes.job_fingerprints(jobs, length=False)[run]
    for other_work, expected in (("another work", False), (work, True)):
        with open(runner.marker_path(job), "w") as f:
            json.dump(dict(cmd=store.portable(job["cmd"], out), scene_fp="other stops", work_fp=other_work), f)
        if runner.resumable(job, out, fp, work) != expected:
            fails.append(f"a checkpoint of {'the same' if expected else 'another'} scene less its stop "
                         f"keys counts as resumable: {not expected}")
    entry = session()["jobs"].get(run, {})
    with open(os.path.join(job["out"], "argv.txt")) as f:
        argv = f.read().splitlines()[-1]
    if not entry.get("resumed") or entry.get("scene_fp") != fp or "--resume" not in argv or \
            "--set run.max_distortional_strain=0" not in argv or "--set run.time=" not in argv:
        fails.append(f"a run whose scene changed in its stop keys only did not go on with them: {entry}, {argv}")
    # ... unless its checkpoint is past the new run.time (V1 smoke: 4 s): it starts again.
    m = store.load(st)
    m["jobs"].pop(run)
    store.save(st, m)
    open(os.path.join(job["out"], "checkpoint.h5"), "w").close()
    with open(os.path.join(job["out"], "summary.json"), "w") as f:
        json.dump({"status": "interrupted", "n_steps": 10, "simulated_time_s": 5.0}, f)
    with open(runner.marker_path(job), "w") as f:
        json.dump(dict(cmd=store.portable(job["cmd"], out), scene_fp="other stops", work_fp=work), f)
    entry = session()["jobs"].get(run, {})
    with open(os.path.join(job["out"], "argv.txt")) as f:
        argv = f.read().splitlines()[-1]
    if entry.get("resumed") or "--resume" in argv or entry.get("rc") != 0:
        fails.append(f"a run past its scene's new run.time went on from its checkpoint: {entry}, {argv}")
    return fails


def check_fingerprints(st, out, jobs, full_text):
    """Part 5: a changed value in v9_q400.toml makes its stored member stale; a comment and
    spacing do not."""
    scene = f"{studies.CONFIGS}/v9_q400.toml"

    def patched(change):
        return lambda rel: change(scenes.read_worktree(rel)) if rel == scene else scenes.read_worktree(rel)
    value = patched(lambda b: b + b"\n[selftest]\nextra = 1\n")
    comment = patched(lambda b: b.replace(b" = ", b"   =   ", 1) + b"\n# a comment only\n")
    fails = []

    def md(name, read):
        path = os.path.join(out, name)
        report.write(st, os.path.join(out, "runs"), jobs, "smoke", path, os.path.join(out, "img_" + name[:-3]),
                     scenes.job_fingerprints(jobs, read))
        return open(path).read()
    text = md("validation_stale.md", value)
    v9 = text.split("## V9:")[1].split("\n## ")[0]
    row = next((line for line in v9.splitlines() if "| v9_q400 |" in line), "")
    d1 = [line for line in text.splitlines() if "| D1-V9 |" in line]
    if data.STALE not in row or f"Jobs done: {len(jobs) - 1} of {len(jobs)} in the store (0 failed, 1 stale" not in text:
        fails.append("a changed value in v9_q400.toml did not make its stored member read stale")
    # the stale member's s is not used: its place in the rule's list reads "-"
    if not d1 or "**holds**" in d1[0] or "s = -, " not in d1[0]:
        fails.append(f"D1-V9 judged with the stale member's results: {d1[:1]}")
    if "s = -, " in next((line for line in full_text.splitlines() if "| D1-V9 |" in line), ""):
        fails.append("D1-V9 lacks v9_q400's s in the complete report: the stale case proves nothing")
    fp_comment = scenes.job_fingerprints(jobs, comment)
    if fp_comment != scenes.job_fingerprints(jobs) or store.split(store.load(st), jobs, os.path.join(out, "runs"), fp_comment)[1]:
        fails.append("a comment-only change in v9_q400.toml made a member stale")
    run = next(j for j in jobs if j.startswith("run:V9/"))
    if len({scenes.fingerprint(jobs[run]["cmd"], specimen_fp=x) for x in ("a", "b", None)}) != 3:
        fails.append("a run's fingerprint does not change with its specimen's")
    # Another length or stop in the scene of a run and of its specimen (F2): the run's
    # fingerprint changes, not its work fingerprint nor its specimen's.
    f2 = f"{studies.CONFIGS}/f2_eta06.toml"
    longer = lambda rel: scenes.read_worktree(rel).replace(  # noqa: E731
        b"max_distortional_strain = 0.085", b"max_distortional_strain = 0.07", 1) if rel == f2 else scenes.read_worktree(rel)
    run, prep = "run:F2/f2_eta06", "prepare:f2_eta06"
    fp_now, fp_longer = scenes.job_fingerprints(jobs), scenes.job_fingerprints(jobs, longer)
    if fp_longer[run] == fp_now[run] or fp_longer[prep] != fp_now[prep] or \
            scenes.job_fingerprints(jobs, longer, length=False) != scenes.job_fingerprints(jobs, length=False):
        fails.append("a new stop key changed the specimen's or the work fingerprint, or not the run's")
    return fails


def check_report(text, out, partial):
    fails = [f"no section {e.id}" for e in studies.EXPERIMENTS if f"## {e.id}:" not in text]
    fails += [f"missing figure {img}" for img in re.findall(r"!\[[^]]*\]\(([^)]+)\)", text)
              if not os.path.isfile(os.path.join(out, img))]
    # Braces are left from an f-string that lost its f (the session lines once printed
    # `{s.get('engine_version', 'unknown')}`); the report has none of its own.
    fails += [f"unformatted: {line[:120]}" for line in text.splitlines() if "{" in line or "}" in line]
    # A decided verdict names its numbers: an empty list before the rule (": (rule") means it
    # was judged on nothing (F2's R1 before T1's section was visible to it).
    fails += [f"decided on no numbers: {line[:120]}" for line in text.splitlines()
              if ("**holds**" in line or "**does not hold**" in line) and re.search(r":\s+\(rule", line)]
    if not partial:
        fails += [f"undecided: {line[:120]}" for line in text.splitlines() if "**undecided**" in line]
        fails += [f"not comparable: {line[:120]}" for line in text.splitlines() if "**not comparable**" in line]
        fails += [f"rule {r} judges nothing in the smoke tier" for r in rules.RULES if f"| {r} |" not in text]
        fails += [f"no figure: {line[:100]}" for line in text.splitlines() if line.startswith("*(no figure")]
    return fails


def main(argv):
    if len(argv) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    out = argv[0]
    st = os.path.join(out, "store")
    jobs = runner.build_jobs("smoke", [], "dem", os.path.join(out, "runs"))
    fps = scenes.job_fingerprints(jobs)
    manifest = {"tier": "smoke", "total_wall_s": 3.0, "jobs": {},
                "sessions": [{"started": "start 1", "ended": "end 1", "wall_s": 1.0, "jobs_run": 60,
                              "command": "perf/validate --tier smoke --max-hours 1", "engine_version": "selftest"},
                             {"started": "start 2", "ended": "end 2", "wall_s": 2.0, "jobs_run": 62,
                              "command": "perf/validate --tier smoke --jobs 1 --threads 2", "engine_version": "selftest",
                              "parallel": 1, "threads": 2}]}
    for j, job in jobs.items():
        rng = np.random.default_rng(zlib.crc32(j.encode()))
        fake_run(store.job_dir(st, job, os.path.join(out, "runs")), rng)   # specimens too: their ball count
        manifest["jobs"][j] = dict(cmd=store.portable(job["cmd"], os.path.join(out, "runs")), rc=0,
                                   wall_s=1.0, engine_version="selftest", session=2, scene_fp=fps[j])
    manifest["jobs"]["prepare:v1_burgers_creep"]["earlier_wall_s"] = [1.0]
    v1 = manifest["jobs"]["run:V1/v1_burgers_creep"]   # a job run on two threads (--threads 2)
    v1["cmd"] = v1["cmd"].replace("--threads 1", "--threads 2")
    store.save(st, manifest)
    with open(os.path.join(st, changes.FILE), "w") as f:   # a previous report to compare with
        json.dump({"source": "selftest", "verdicts": [
            {"key": "D1", "exp": "V9", "word": "undecided", "text": "-"},
            {"key": "K4", "exp": "E3", "word": "holds", "text": "-"}]}, f)
    md = os.path.join(out, "validation.md")
    report.write(st, os.path.join(out, "runs"), jobs, "smoke", md, os.path.join(out, "img"))
    text = open(md).read()
    fails = check_report(text, out, False)
    if "Not run yet" in text or "| not run yet |" in text or f"Jobs done: {len(jobs)} of {len(jobs)}" not in text:
        fails.append("the complete store reads as partial")
    if "except `run:V1/v1_burgers_creep` on 2 threads" not in text:
        fails.append("V1's wall time does not say that its run used 2 threads")
    if "62 jobs (1 at a time, 2 threads each), engine `selftest`" not in text:
        fails.append("session 2's line does not give its jobs and threads")
    for want in ("| D1 / V9 | D1-V9 | undecided | ", "tightened rule: s read where H > 0",
                 "| K4 / E3 | - | holds | removed | E1/E3 s is not a rule quantity",
                 "| D4 / T2 | D4-T2 | - | ", "## Differences from the reference study, and why",
                 "## Windows and comparable rows", "(rule D1-V9: ", "local_s.png"):
        if want not in text:
            fails.append(f"validation.md lacks {want!r} (verdict changes, windows, differences)")
    fails += check_fingerprints(st, out, jobs, text)
    n_fig = len(re.findall(r"!\[", text))
    n_verdicts = text.count("**holds**") + text.count("**does not hold**")
    # Part 2: E3, V7 and C1 not run, one T1 member and its specimen not run.
    gone = [j for j, job in jobs.items() if job["experiment"] in ("E3", "V7", "C1")
            or j in ("run:T1/t1_eta06", "prepare:t1_eta06")]
    for j in gone:
        manifest["jobs"].pop(j)
    store.save(st, manifest)
    md = os.path.join(out, "validation_partial.md")
    report.write(st, os.path.join(out, "runs"), jobs, "smoke", md, os.path.join(out, "img_partial"))
    text = open(md).read()
    fails += check_report(text, out, True)
    for e in ("E3", "V7", "C1"):
        sec = text.split(f"## {e}:")[1].split("\n## ")[0]
        if "Not run yet: none of its" not in sec:
            fails.append(f"partial report: {e} does not read not run yet")
    t1 = text.split("## T1:")[1].split("\n## ")[0]
    if "not run yet" not in t1 or "jobs done" not in t1:
        fails.append("partial report: T1 does not show its missing member")
    if f"Jobs done: {len(jobs) - len(gone)} of {len(jobs)}" not in text or "**the study is partial**" not in text:
        fails.append("partial report: no count of the jobs done")
    fails += check_own_session() + check_runner(out)
    fails += selfcases.window_cases() + selfcases.rule_cases()
    for f in fails:
        print(f"selftest: {f}")
    print(f"selftest: {n_fig} figures, {n_verdicts} verdicts; partial report of {len(jobs) - len(gone)} of "
          f"{len(jobs)} jobs; runner sessions; {len(fails)} failures")
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
