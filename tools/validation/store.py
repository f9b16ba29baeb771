"""The committed results store of perf/validate: validation/store/<tier>/ (issue 8).

Run directories do not outlive a session; the store does (it is committed). Per completed
job, STORE/<experiment>/<member>/ (runs) or STORE/specimens/<key>/ (prepares) holds its
summary.json, a run's history columns that the report reads as history.csv.gz (at most
MAX_ROWS rows, evenly spaced), and, for a job that failed, the end of its log. Specimens
(specimen.h5) are not stored: a later session prepares a specimen again when runs that need
it remain. STORE/manifest.json: the sessions (start, end, wall time, command, engine
version) and per job its command (binary as `dem`, the run folder as `OUT`), the
fingerprint of the scene it ran (`scene_fp`, scenes.py), exit status, wall time, engine
version and session; the report is written from the store alone.
"""
import gzip
import json
import os
import re
import shlex
import shutil

import numpy as np

from . import scenes

# History columns the report's figures and rules read (sec_*.py).
COLUMNS = ["time", "axial_strain", "radial_strain", "volumetric_strain", "distortional_strain",
           "coordination_number", "bonds/broken", "walls/top/stress",
           "spheres/lower/porosity", "spheres/upper/porosity",
           "spheres/lower/coordination_number", "spheres/upper/coordination_number",
           "radial_gauges_in_contact"]
MAX_ROWS = 2000
OK_RC = {"prepare": (0,), "run": (0, 3)}   # dem run exits 3 for an unstable (final) run


def default_dir(tier):
    return os.path.join("validation", "store", tier)


def portable(cmd, out):
    """A job's command as one line, without what differs between sessions: the binary
    (`dem`), the run folder (`OUT`)."""
    out = os.path.normpath(out)
    return shlex.join(["dem"] + ["OUT" + a[len(out):] if a == out or a.startswith(out + os.sep) else a
                                 for a in cmd[1:]])


def job_dir(store, job, out):
    return os.path.join(store, os.path.relpath(job["out"], out))


def load(store):
    try:
        with open(os.path.join(store, "manifest.json")) as f:
            return json.load(f)
    except OSError:
        return {"sessions": [], "jobs": {}}


def save(store, manifest):
    os.makedirs(store, exist_ok=True)
    path = os.path.join(store, "manifest.json")
    with open(path + ".tmp", "w") as f:
        json.dump(manifest, f, indent=1, sort_keys=True)
        f.write("\n")
    os.replace(path + ".tmp", path)


THREADS = re.compile(r" --threads (\d+)")   # in a portable command


def same_work(a, b):
    """Two portable commands that compute the same results: equal but for --threads N, as
    results are bit-identical for any thread count (ARCHITECTURE.md, determinism)."""
    return a is not None and THREADS.sub("", a) == THREADS.sub("", b)


def split(manifest, jobs, out, fps=None):
    """(current, stale) store entries of `jobs`. Current: made by the command the study gives
    the job now (same_work) from a scene whose fingerprint (scenes.py: the resolved scene,
    its --set and a run's specimen) equals the one recorded in the entry. Stale: the same
    command but another or no recorded fingerprint, i.e. its scene changed since it was
    stored; the report shows it as such and uses none of its results."""
    fps = scenes.job_fingerprints(jobs) if fps is None else fps
    got = manifest.get("jobs", {})
    same = [j for j, job in jobs.items() if j in got and same_work(got[j].get("cmd"), portable(job["cmd"], out))]
    return ({j: got[j] for j in same if got[j].get("scene_fp") == fps[j]},
            {j: got[j] for j in same if got[j].get("scene_fp") != fps[j]})


def current(manifest, jobs, out, fps=None):
    """Store entries of `jobs` made by the command and the scene the study gives them now."""
    return split(manifest, jobs, out, fps)[0]


def done(entry, job):
    return entry is not None and entry.get("rc") in OK_RC[job["kind"]]


def write_history(path, cols):
    """cols: {name: 1-D array}, equal lengths; evenly spaced rows, first and last kept."""
    n = len(next(iter(cols.values())))
    rows = np.unique(np.linspace(0, n - 1, min(n, MAX_ROWS)).round().astype(int)) if n else []
    data = np.column_stack([np.asarray(v, float)[rows] for v in cols.values()]) if n else np.zeros((0, len(cols)))
    with open(path, "wb") as raw, gzip.GzipFile(fileobj=raw, mode="wb", mtime=0, filename="") as f:
        f.write((",".join(cols) + "\n").encode())
        np.savetxt(f, data, fmt="%.7g", delimiter=",")


def read_history(path):
    """{name: array} of a history.csv.gz ({} when absent)."""
    try:
        with gzip.open(path, "rt") as f:
            names = f.readline().strip().split(",")
            data = np.loadtxt(f, delimiter=",", ndmin=2)
    except OSError:
        return {}
    return {n: data[:, i] for i, n in enumerate(names)} if data.size else {n: np.zeros(0) for n in names}


def put(store, job, out, log_path, rc):
    """Copies what the report needs of a finished job from its run directory into the store."""
    dst = job_dir(store, job, out)
    shutil.rmtree(dst, ignore_errors=True)
    os.makedirs(dst)
    src = job["out"]
    if os.path.isfile(os.path.join(src, "summary.json")):
        shutil.copyfile(os.path.join(src, "summary.json"), os.path.join(dst, "summary.json"))
    h5_path = os.path.join(src, "history.h5")
    if job["kind"] == "run" and os.path.isfile(h5_path):
        import h5py
        with h5py.File(h5_path, "r") as h5:
            cols = {c: h5[c][()] for c in COLUMNS if c in h5 and h5[c].ndim == 1}
        if cols:
            write_history(os.path.join(dst, "history.csv.gz"), cols)
    if rc not in OK_RC[job["kind"]] and log_path and os.path.isfile(log_path):
        with open(log_path, "rb") as f:
            f.seek(max(0, os.path.getsize(log_path) - 4000))
            tail = f.read().decode(errors="replace")
        with open(os.path.join(dst, "log_tail.txt"), "w") as f:
            f.write(tail)


def size_report(store):
    """(bytes per job folder, total bytes) of a store."""
    per = {}
    for root, _, files in os.walk(store):
        rel = os.path.relpath(root, store)
        for name in files:
            if rel != ".":
                per[rel] = per.get(rel, 0) + os.path.getsize(os.path.join(root, name))
    total = sum(os.path.getsize(os.path.join(r, n)) for r, _, fs in os.walk(store) for n in fs)
    return per, total
