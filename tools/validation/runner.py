"""Job graph and two-core scheduler of perf/validate.

Jobs: one `dem prepare` per specimen (OUT/specimens/KEY/), one `dem run` per member
(OUT/<experiment>/<member>/), each with --threads 1 and OMP_WAIT_POLICY=passive, `jobs` at a
time, longest estimate first, a run only once its specimen exists. A job is skipped when it
already completed with the same command (manifest entry with an exit status, or a run
directory whose summary.json is final and that the manifest does not know), so an
interrupted validation resumes; a partial directory, or one made by another command (the
study changed), is removed and the job rerun. OUT/manifest.json records every job's command, exit
status and wall time, the sessions' wall times and the engine version (`dem info`).
"""
import json
import os
import shutil
import signal
import subprocess
import time
from datetime import datetime, timezone

from . import studies

FINAL = {"finished", "unstable"}


def now():
    return datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M:%S UTC")


def engine_version(dem):
    try:
        out = subprocess.run([dem, "info", "--threads", "1"], capture_output=True, text=True,
                             timeout=60).stdout
        return out.splitlines()[0].replace("asphalt-dem ", "") if out else "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def build_jobs(tier, only, dem, out):
    """Ordered dict id -> job for the selected experiments (with the specimens they need)."""
    jobs = {}
    for exp in studies.EXPERIMENTS:
        if only and exp.id not in only:
            continue
        for mem in studies.selected_members(exp, tier):
            sets = studies.member_sets(exp, mem, tier)
            cmd = [dem, "run", f"{studies.CONFIGS}/{mem.scene}.toml", "--threads", "1",
                   "--out", os.path.join(out, exp.id, mem.name)]
            need = None
            if mem.specimen:
                sp = studies.SPECIMENS[mem.specimen]
                need = f"prepare:{sp.key}"
                if need not in jobs:
                    jobs[need] = dict(kind="prepare", experiment=exp.id, specimen=sp.key,
                                      scene=sp.scene, est_s=sp.est_s, needs=None,
                                      out=os.path.join(out, "specimens", sp.key),
                                      cmd=[dem, "prepare", f"{studies.CONFIGS}/{sp.scene}.toml",
                                           "--threads", "1", "--out",
                                           os.path.join(out, "specimens", sp.key)]
                                      + [a for s in studies.specimen_sets(sp, tier)
                                         for a in ("--set", s)])
                cmd += ["--specimen", os.path.join(out, "specimens", sp.key, "specimen.h5")]
            cmd += [a for s in sets for a in ("--set", s)]
            jobs[f"run:{exp.id}/{mem.name}"] = dict(
                kind="run", experiment=exp.id, member=mem.name, scene=mem.scene, seed=mem.seed,
                specimen=mem.specimen, est_s=mem.est_s, needs=need,
                out=os.path.join(out, exp.id, mem.name), cmd=cmd)
    return jobs


def estimate(jobs, n_jobs):
    """Per-experiment and total core-seconds, and the wall time of n_jobs lanes filled
    longest first, from the study's full-size estimates (studies.py est_s)."""
    lanes, per_exp = [0.0] * n_jobs, {}
    for j in sorted(jobs, key=lambda j: -jobs[j]["est_s"]):
        lanes[lanes.index(min(lanes))] += jobs[j]["est_s"]
        per_exp[jobs[j]["experiment"]] = per_exp.get(jobs[j]["experiment"], 0) + jobs[j]["est_s"]
    return per_exp, sum(per_exp.values()), max(lanes)


def load_manifest(out):
    path = os.path.join(out, "manifest.json")
    if os.path.isfile(path):
        with open(path) as f:
            return json.load(f)
    return {"sessions": [], "jobs": {}}


def save_manifest(out, manifest):
    path = os.path.join(out, "manifest.json")
    with open(path + ".tmp", "w") as f:
        json.dump(manifest, f, indent=1)
    os.replace(path + ".tmp", path)


def summary_status(run_dir):
    try:
        with open(os.path.join(run_dir, "summary.json")) as f:
            return json.load(f).get("status", "prepared")
    except (OSError, ValueError):
        return None


def state(job, entry, retry_failed):
    """'ok' (complete, usable), 'failed' (complete with an error: not rerun unless
    retry_failed) or None (to run). Commands compare without the binary's path."""
    if entry and entry.get("cmd", [])[1:] != job["cmd"][1:]:
        return None   # the study changed this job: run it again
    if entry and entry.get("rc") is not None:
        if entry["rc"] in (0, 3):
            return "ok" if summary_status(job["out"]) is not None else None
        return None if retry_failed else "failed"
    status = summary_status(job["out"])
    if job["kind"] == "prepare":
        usable = status is not None and os.path.isfile(os.path.join(job["out"], "specimen.h5"))
    else:
        usable = status in FINAL
    return "ok" if usable else None


def run_jobs(jobs, out, dem, n_jobs, retry_failed, say):
    """Runs what is not complete yet; returns the session record."""
    os.makedirs(os.path.join(out, "logs"), exist_ok=True)
    manifest = load_manifest(out)
    manifest["engine_version"] = engine_version(dem)
    manifest["dem"] = dem
    states = {j: state(job, manifest["jobs"].get(j), retry_failed) for j, job in jobs.items()}
    done = {j for j, s in states.items() if s == "ok"}
    for j in done:   # adopt runs made before the manifest knew them
        if j not in manifest["jobs"]:
            manifest["jobs"][j] = dict(jobs[j], rc=0, wall_s=None, adopted=True)
    todo = sorted((j for j, s in states.items() if s is None), key=lambda j: -jobs[j]["est_s"])
    say(f"{len(jobs)} jobs, {len(done)} already complete, {len(jobs) - len(done) - len(todo)} "
        f"failed before (--retry-failed reruns them), {len(todo)} to run ({n_jobs} at a time)")
    session = dict(started=now(), jobs_run=0, wall_s=0.0)
    manifest["sessions"].append(session)
    env = dict(os.environ, OMP_WAIT_POLICY="passive", OMP_NUM_THREADS="1", OMP_PROC_BIND="false")

    def stop(signum, frame):   # SIGTERM, and SIGINT where a background start ignored it
        raise KeyboardInterrupt
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, stop)
    running, t0 = {}, time.monotonic()
    try:
        while todo or running:
            for j in list(todo):
                if len(running) >= n_jobs:
                    break
                need = jobs[j]["needs"]
                if need and need not in done:
                    if need not in todo and need not in running:   # its specimen failed
                        todo.remove(j)
                        manifest["jobs"][j] = dict(jobs[j], rc=None, skipped=f"{need} failed")
                    continue
                todo.remove(j)
                shutil.rmtree(jobs[j]["out"], ignore_errors=True)
                os.makedirs(os.path.dirname(jobs[j]["out"]), exist_ok=True)
                log = open(os.path.join(out, "logs", j.replace(":", "_").replace("/", "_") + ".log"), "w")
                proc = subprocess.Popen(jobs[j]["cmd"], stdout=log, stderr=subprocess.STDOUT, env=env)
                running[j] = (proc, time.monotonic(), log)
                say(f"start {j}")
            time.sleep(0.5)
            for j, (proc, start, log) in list(running.items()):
                rc = proc.poll()
                if rc is None:
                    continue
                log.close()
                del running[j]
                wall = time.monotonic() - start
                manifest["jobs"][j] = dict(jobs[j], rc=rc, wall_s=round(wall, 2), ended=now(),
                                           log=os.path.relpath(log.name, out))
                if rc == 0 or (rc == 3 and jobs[j]["kind"] == "run"):
                    done.add(j)
                session["jobs_run"] += 1
                session["wall_s"] = round(time.monotonic() - t0, 1)
                save_manifest(out, manifest)
                say(f"done  {j}: exit {rc}, {wall:.0f} s ({len(done)}/{len(jobs)})")
    except KeyboardInterrupt:
        for j, (proc, _, log) in running.items():
            proc.terminate()
            proc.wait()
            log.close()
            shutil.rmtree(jobs[j]["out"], ignore_errors=True)
        say("interrupted: partial run directories removed; rerun the same command to resume")
        raise
    finally:
        session["ended"] = now()
        session["wall_s"] = round(time.monotonic() - t0, 1)
        if not session["jobs_run"]:   # nothing left to run: not a session of the study
            manifest["sessions"].remove(session)
        manifest["total_wall_s"] = round(sum(s["wall_s"] for s in manifest["sessions"]), 1)
        save_manifest(out, manifest)
    return manifest
