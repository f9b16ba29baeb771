"""Job graph and two-core scheduler of perf/validate.

Jobs: one `dem prepare` per specimen (OUT/specimens/KEY/), one `dem run` per member
(OUT/<experiment>/<member>/), each with --threads T (1 unless told) and
OMP_WAIT_POLICY=passive, `jobs` at a time. The thread count is not part of a job's identity in
the store: results are bit-identical for any count (ARCHITECTURE.md, determinism), so T > 1
serves the last long jobs of a study. A job that ends goes into the committed store
(store.py) at once with the fingerprint of its scene (scenes.py); a job the store holds with
the same command and fingerprint is done and skipped (one that failed is rerun only with
retry_failed; one whose scene changed since is run again), so successive sessions continue the study. A stored specimen whose specimen.h5 is not in OUT
(a new session) is prepared again when runs that need it remain. Runs whose specimen is
ready start first (longest first), then new specimens, so a session that stops leaves few
prepared specimens unused. max_hours: no job starts after that much wall time, running ones
finish. Runs write a checkpoint every CHECKPOINT_EVERY of wall time (`dem run
--checkpoint-every`), and beside their run directory a marker (OUT/<experiment>/<member>.job.json)
with the job's command and scene fingerprint; a run that did not end (the session stopped, the
runner or dem was killed) is continued by the next session with `dem run --resume` from its last
checkpoint, bit for bit the run in one go (tests/e2e/test_checkpoint.cpp), as long as its command
and scene are the study's still. A scene changed only in its length and stop keys
(scenes.LENGTH_KEYS: the marker's work fingerprint is the study's) goes on too, with the new
values given as `--set`, unless its summary at the checkpoint is already past one of them (the
run in one go would have ended earlier: it starts again). A resume that dem refuses (an
unreadable checkpoint) starts the run again. SIGINT/SIGTERM stop the running jobs: a run in its main stage writes its checkpoint
and keeps its directory for the next session, other partial directories are removed.
"""
import json
import os
import shutil
import signal
import subprocess
import time
from datetime import datetime, timezone

from . import scenes, store, studies


def now():
    return datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M:%S UTC")


def engine_version(dem):
    try:
        out = subprocess.run([dem, "info", "--threads", "1"], capture_output=True, text=True,
                             timeout=60).stdout
        return out.splitlines()[0].replace("asphalt-dem ", "") if out else "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def build_jobs(tier, only, dem, out, threads=1):
    """Ordered dict id -> job for the selected experiments (with the specimens they need)."""
    jobs = {}
    for exp in studies.EXPERIMENTS:
        if only and exp.id not in only:
            continue
        for mem in studies.selected_members(exp, tier):
            sets = studies.member_sets(exp, mem, tier)
            cmd = [dem, "run", f"{studies.CONFIGS}/{mem.scene}.toml", "--threads", str(threads),
                   "--out", os.path.join(out, exp.id, mem.name)]
            need = None
            if mem.specimen:
                sp = studies.SPECIMENS[mem.specimen]
                need = f"prepare:{sp.key}"
                if need not in jobs:
                    jobs[need] = dict(kind="prepare", experiment=exp.id, specimen=sp.key,
                                      scene=sp.scene, est_s=sp.est_s, needs=None, threads=threads,
                                      out=os.path.join(out, "specimens", sp.key),
                                      cmd=[dem, "prepare", f"{studies.CONFIGS}/{sp.scene}.toml",
                                           "--threads", str(threads), "--out",
                                           os.path.join(out, "specimens", sp.key)]
                                      + [a for s in studies.specimen_sets(sp, tier)
                                         for a in ("--set", s)])
                cmd += ["--specimen", os.path.join(out, "specimens", sp.key, "specimen.h5")]
            cmd += [a for s in sets for a in ("--set", s)]
            jobs[f"run:{exp.id}/{mem.name}"] = dict(
                kind="run", experiment=exp.id, member=mem.name, scene=mem.scene, seed=mem.seed,
                specimen=mem.specimen, est_s=mem.est_s, needs=need, threads=threads,
                out=os.path.join(out, exp.id, mem.name), cmd=cmd)
    return jobs


def without(jobs, skip):
    """jobs less those named in skip (ids as the store manifest names them) and the runs
    whose specimen preparation is skipped; ValueError for an id not in jobs."""
    unknown = sorted(set(skip) - set(jobs))
    if unknown:
        raise ValueError(f"no job {', '.join(unknown)} in this selection; job ids are "
                         "prepare:SPECIMEN and run:EXPERIMENT/MEMBER, as in the store manifest")
    return {j: job for j, job in jobs.items() if j not in skip and job["needs"] not in skip}


# Wall time between a run's checkpoints: at most what a killed session loses of each run.
CHECKPOINT_EVERY = os.environ.get("DEM_VALIDATE_CHECKPOINT_EVERY", "300s")
RC_INTERRUPTED = (130, 143, -2, -9, -15)   # dem stopped by SIGINT / SIGTERM (exit 128 + n) or killed


def marker_path(job):
    """The marker beside a run directory: the command and scene it was started with."""
    return job["out"] + ".job.json"


def read_marker(job):
    """The marker of job's run directory ({} when there is none or it is unreadable)."""
    try:
        with open(marker_path(job)) as f:
            return json.load(f)
    except (OSError, ValueError):
        return {}


def resumable(job, out, fp, work_fp=None):
    """Whether job's run directory holds a checkpoint of this very job for `dem run --resume`:
    the marker's command is the study's now, and its scene fingerprint, or (work_fp given) its
    work fingerprint (the scene less its length and stop keys)."""
    if job["kind"] != "run" or not os.path.isfile(os.path.join(job["out"], "checkpoint.h5")):
        return False
    m = read_marker(job)
    same_scene = m.get("scene_fp") == fp or (work_fp is not None and m.get("work_fp") == work_fp)
    return store.same_work(m.get("cmd"), store.portable(job["cmd"], out)) and same_scene


def past_stops(job, read=scenes.read_worktree):
    """Why job's kept run is already past the length or a stop of its scene now ("" if it is
    not), from its summary.json at the checkpoint: a resume would end it at its next check,
    later than the run in one go. (Engines before 6889cc8 wrote 0 for the time and the axial
    strain of an interrupted run; steps and |E| were right.)"""
    try:
        with open(os.path.join(job["out"], "summary.json")) as f:
            s = json.load(f)
    except (OSError, ValueError):
        return ""
    run, res = scenes.command_scene(job["cmd"], read).get("run", {}), s.get("results", {})
    # (scene key, value at the checkpoint, past when at it: a strain is judged before the step)
    for key, value, at in (("steps", s.get("n_steps", 0), False),
                           ("time", s.get("simulated_time_s", 0), False),
                           ("max_axial_strain", abs(res.get("axial_strain", 0)), True),
                           ("max_distortional_strain", abs(res.get("distortional_strain", 0)), True)):
        limit = run.get(key, 0)
        if limit and (value >= limit if at else value > limit):
            return f"run.{key} = {limit}, {value:.6g} at its checkpoint"
    return ""


def launch_cmd(job, resume):
    """The command that starts (or, resume, continues) job: a run checkpoints as it goes, and
    goes on with the length and stop keys of its scene now. (The store keys jobs by
    job["cmd"], which has none of these flags.)"""
    if job["kind"] != "run":
        return job["cmd"]
    every = ["--checkpoint-every", CHECKPOINT_EVERY]
    if resume:
        return [job["cmd"][0], "run", "--resume", job["out"], "--threads", str(job["threads"])] + \
            scenes.length_overrides(job["cmd"]) + every
    return job["cmd"] + every


def own_session(cmd, nice, **popen_args):
    """Start cmd in its own session (a signal to the runner's process group, Ctrl-C, then
    reaches it only as the runner's one SIGTERM, which lets dem write its checkpoint; a second
    signal would end it at once), scheduled at `nice`. With Linux's autogroup a new session is
    its own scheduling group at nice 0, whatever the process's own nice: `nice perf/validate`
    would no longer yield the cores to a build (seen: three validation jobs at nice 19 took
    47 % of a core each beside a build at nice 0). So the group gets `nice` too."""
    proc = subprocess.Popen(cmd, start_new_session=True, **popen_args)
    try:
        with open(f"/proc/{proc.pid}/autogroup", "w") as f:
            f.write(str(nice))
    except OSError:   # no autogroup (another kernel): the process's own nice applies
        pass
    return proc


def summary_wall_s(run_dir):
    """total_wall_time_s of a run's summary.json (its pieces over every session), 0 if none."""
    try:
        with open(os.path.join(run_dir, "summary.json")) as f:
            return round(float(json.load(f).get("total_wall_time_s", 0)), 2)
    except (OSError, ValueError, TypeError):
        return 0.0


def forget_run_dir(job):
    shutil.rmtree(job["out"], ignore_errors=True)
    if os.path.exists(marker_path(job)):
        os.remove(marker_path(job))


def estimate(jobs, n_jobs):
    """Per-experiment and total core-seconds, and the wall time of n_jobs lanes filled
    longest first, from the study's full-size estimates (studies.py est_s)."""
    lanes, per_exp = [0.0] * n_jobs, {}
    for j in sorted(jobs, key=lambda j: -jobs[j]["est_s"]):
        lanes[lanes.index(min(lanes))] += jobs[j]["est_s"]
        per_exp[jobs[j]["experiment"]] = per_exp.get(jobs[j]["experiment"], 0) + jobs[j]["est_s"]
    return per_exp, sum(per_exp.values()), max(lanes)




def states(jobs, entries, retry_failed, resume=()):
    """{job: 'ok' | 'failed' | None (to run)} from the current store entries; resume: the
    runs that go on from a checkpoint (they need no specimen)."""
    st = {j: None if j not in entries else "ok" if store.done(entries[j], job)
          else None if retry_failed else "failed" for j, job in jobs.items()}
    for j, job in jobs.items():   # specimens are not stored: prepare again for runs to do
        need = job["needs"]
        if st[j] is None and need and st[need] == "ok" and j not in resume and \
                not os.path.isfile(os.path.join(jobs[need]["out"], "specimen.h5")):
            st[need] = None
    return st


def run_jobs(jobs, out, store_dir, dem, n_jobs, retry_failed, max_hours, info, say):
    """Runs what the store does not hold yet; info: tier and command of this session."""
    os.makedirs(os.path.join(out, "logs"), exist_ok=True)
    manifest = store.load(store_dir)
    manifest.update(info)
    version = engine_version(dem)
    fps = scenes.job_fingerprints(jobs)   # the scenes as they are now (store.split)
    works = scenes.job_fingerprints(jobs, length=False)
    entries = store.current(manifest, jobs, out, fps)
    resume = {j for j, job in jobs.items() if j not in entries and resumable(job, out, fps[j], works[j])}
    for j in sorted(resume):
        past = past_stops(jobs[j]) if read_marker(jobs[j]).get("scene_fp") != fps[j] else ""
        if past:
            resume.discard(j)
            say(f"{j}: its scene's new length or stops end before its checkpoint ({past}): starting it again")
    st = states(jobs, entries, retry_failed, resume)
    done = {j for j, s in st.items() if s == "ok"}
    todo = sorted((j for j, s in st.items() if s is None),   # runs from a checkpoint first
                  key=lambda j: (jobs[j]["kind"] != "run", j not in resume, -jobs[j]["est_s"]))
    say(f"{len(jobs)} jobs: {len(done)} in the store {store_dir}, {len(jobs) - len(done) - len(todo)} "
        f"failed before (--retry-failed reruns them), {len(todo)} to run ({n_jobs} at a time"
        + (f", none started after {max_hours} h" if max_hours is not None else "") + ")"
        + (f"; {len(resume)} go on from their checkpoints" if resume else ""))
    session = dict(started=now(), command=info.get("command"), engine_version=version,
                   max_hours=max_hours, parallel=n_jobs, jobs_run=0, wall_s=0.0,
                   threads=max((job["threads"] for job in jobs.values()), default=1))
    manifest["sessions"].append(session)
    env = dict(os.environ, OMP_WAIT_POLICY="passive", OMP_NUM_THREADS="1", OMP_PROC_BIND="false")

    def stop(signum, frame):   # SIGTERM, and SIGINT where a background start ignored it
        raise KeyboardInterrupt
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, stop)
    running, t0 = {}, time.monotonic()
    deadline = t0 + 3600 * max_hours if max_hours is not None else float("inf")
    session["stopped"] = "complete"
    try:
        while running or (todo and time.monotonic() < deadline):
            for j in list(todo):
                if len(running) >= n_jobs or time.monotonic() >= deadline:
                    break
                need = jobs[j]["needs"]
                if need and need not in done and j not in resume:
                    if need not in todo and need not in running:   # its specimen failed
                        todo.remove(j)
                        say(f"skip  {j}: {need} failed")
                    continue
                todo.remove(j)
                if j not in resume:
                    forget_run_dir(jobs[j])
                    os.makedirs(os.path.dirname(jobs[j]["out"]), exist_ok=True)
                    if jobs[j]["kind"] == "run":
                        with open(marker_path(jobs[j]), "w") as f:
                            json.dump(dict(cmd=store.portable(jobs[j]["cmd"], out), scene_fp=fps[j],
                                           work_fp=works[j], started=now(), engine_version=version),
                                      f, indent=1)
                elif read_marker(jobs[j]).get("scene_fp") != fps[j]:   # new length or stop keys
                    marker = dict(read_marker(jobs[j]), scene_fp=fps[j], work_fp=works[j])
                    marker.setdefault("stops_changed", []).append(now())
                    with open(marker_path(jobs[j]), "w") as f:
                        json.dump(marker, f, indent=1)
                log = open(os.path.join(out, "logs", j.replace(":", "_").replace("/", "_") + ".log"),
                           "a" if j in resume else "w")
                proc = own_session(launch_cmd(jobs[j], j in resume), os.nice(0), stdout=log,
                                   stderr=subprocess.STDOUT,
                                   env=dict(env, OMP_NUM_THREADS=str(jobs[j]["threads"])))
                running[j] = (proc, time.monotonic(), log)
                say(f"start {j}" + (" (from its checkpoint)" if j in resume else ""))
            time.sleep(0.5)
            for j, (proc, start, log) in list(running.items()):
                rc = proc.poll()
                if rc is None:
                    continue
                log.close()
                del running[j]
                wall = time.monotonic() - start
                if j in resume and rc == 2:   # dem refused the checkpoint: start the run again
                    resume.discard(j)
                    need = jobs[j]["needs"]   # (a resumed run was not waiting for its specimen)
                    if need and not os.path.isfile(os.path.join(jobs[need]["out"], "specimen.h5")):
                        done.discard(need)
                        if need not in todo:
                            todo.insert(0, need)
                    todo.insert(0, j)
                    say(f"resume of {j} refused (exit 2, log {log.name}): starting it again")
                    continue
                if rc in RC_INTERRUPTED:   # stopped from outside: not a result of the job
                    session["jobs_stopped"] = session.get("jobs_stopped", 0) + 1
                    if resumable(jobs[j], out, fps[j], works[j]):
                        resume.add(j)
                        say(f"stop  {j}: exit {rc} after {wall:.0f} s; the next session goes on "
                            "from its checkpoint")
                    else:
                        forget_run_dir(jobs[j])
                        say(f"stop  {j}: exit {rc} after {wall:.0f} s, no checkpoint; the next "
                            "session starts it again")
                    continue
                started = read_marker(jobs[j])
                if os.path.exists(marker_path(jobs[j])):
                    os.remove(marker_path(jobs[j]))
                entry = dict(cmd=store.portable(jobs[j]["cmd"], out), scene_fp=fps[j], rc=rc, wall_s=round(wall, 2),
                             ended=now(), engine_version=version, session=len(manifest["sessions"]))
                if j in resume:   # the run's wall time over every session, as its summary sums it
                    entry.update(resumed=True, session_wall_s=entry["wall_s"],
                                 wall_s=max(entry["wall_s"], summary_wall_s(jobs[j]["out"])),
                                 started_engine_version=started.get("engine_version"))
                prev = manifest["jobs"].get(j)
                if prev and store.same_work(prev.get("cmd"), entry["cmd"]) and \
                        prev.get("scene_fp") == fps[j] and store.done(prev, jobs[j]):
                    # a specimen prepared again: its earlier preparations' wall times
                    entry["earlier_wall_s"] = prev.get("earlier_wall_s", []) + [prev.get("wall_s")]
                store.put(store_dir, jobs[j], out, log.name, rc)
                manifest["jobs"][j] = entry
                if store.done(entry, jobs[j]):
                    done.add(j)
                session["jobs_run"] += 1
                session["wall_s"] = round(time.monotonic() - t0, 1)
                store.save(store_dir, manifest)
                say(f"done  {j}: exit {rc}, {wall:.0f} s ({len(done)}/{len(jobs)} done)")
        if todo:
            session["stopped"] = f"--max-hours {max_hours}: {len(todo)} jobs left"
            say(f"time limit of {max_hours} h: {len(todo)} jobs left; the same command continues")
    except KeyboardInterrupt:
        kept = []
        for j, (proc, _, log) in running.items():
            proc.terminate()   # SIGTERM: a run in its main stage writes its checkpoint first
            proc.wait()
            log.close()
            session["jobs_stopped"] = session.get("jobs_stopped", 0) + 1
            if resumable(jobs[j], out, fps[j], works[j]):
                kept.append(j)
            else:
                forget_run_dir(jobs[j])
        session["stopped"] = "interrupted"
        say("interrupted: " + (f"kept at a checkpoint for the next session: {', '.join(kept)}; " if kept else "")
            + "other partial run directories removed; rerun the same command to go on")
        raise
    finally:
        session["ended"] = now()
        session["wall_s"] = round(time.monotonic() - t0, 1)
        if not session["jobs_run"] and not session.get("jobs_stopped"):   # not a session of the study
            manifest["sessions"].remove(session)
        manifest["total_wall_s"] = round(sum(s["wall_s"] for s in manifest["sessions"]), 1)
        store.save(store_dir, manifest)
        if session["jobs_run"] or session.get("jobs_stopped"):
            say(f"store: {store_dir} (commit it: git add {store_dir} && git commit)")
    return manifest
