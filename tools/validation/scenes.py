"""Scenes of the validation study as the engine resolves them, and their fingerprints.

scene_table: a configs/experiments scene merged with its `extends` chain, base first, by the
rules of docs/scene-reference.md ("Scenes built on other scenes"). fingerprint: the resolved
scene of one job with its `--set` overrides applied as the CLI does ("Overrides"), as
canonical JSON -> sha256, first 16 hex digits; a run from a specimen also covers the
specimen's fingerprint. The store (store.py) holds a job as current only while its recorded
fingerprint equals the one computed now, so comments and formatting do not matter, any value
does. A specimen (`dem prepare`) does not depend on the [run] keys that give the main stage's
length and stops (LENGTH_KEYS), so its fingerprint leaves them out (since 2026-12-24:
migrate_specimen_fingerprints.py). The work fingerprint of a run (length=False) leaves them
out too: a run whose scene changed in those only goes on from its checkpoint with them given
as `--set` (length_overrides), as `dem run --resume` allows. `read` gives a file's bytes by its path relative to the repository root (a git
revision's files for migrate_fingerprints.py).
"""
import hashlib
import json
import os
import posixpath
import re
import tomllib

from .studies import CONFIGS

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def read_worktree(rel):
    with open(os.path.join(ROOT, rel), "rb") as f:
        return f.read()


def merge(a, b):
    """b over a in place: tables key by key, a [[wall]] of the same name key by key (others
    appended), every other value replaces."""
    for k, v in b.items():
        if isinstance(v, dict) and isinstance(a.get(k), dict):
            merge(a[k], v)
        elif k == "wall" and isinstance(v, list) and isinstance(a.get(k), list):
            for w in v:
                same = next((x for x in a[k] if isinstance(x, dict) and isinstance(w, dict)
                             and "name" in w and x.get("name") == w["name"]), None)
                if same is None:
                    a[k].append(w)
                else:
                    merge(same, w)
        else:
            a[k] = v


def load(rel, read=read_worktree, depth=0):
    """The scene file `rel` (relative to the repository root), its `extends` chain merged."""
    if depth > 16:
        raise ValueError(f"{rel}: `extends` deeper than 16")
    t = tomllib.loads(read(rel).decode())
    base = t.pop("extends", None)
    if base is None:
        return t
    merged = load(posixpath.normpath(posixpath.join(posixpath.dirname(rel), base)), read, depth + 1)
    merge(merged, t)
    return merged


def scene_table(stem, read=read_worktree):
    """A configs/experiments scene by its stem, as a dict."""
    return load(f"{CONFIGS}/{stem}.toml", read)


WALL = re.compile(r"^wall\[(\d+)\]$")


def apply_set(scene, text):
    """One `--set key.path=value`: the value read as a TOML value, else a bare string;
    `wall[N]` indexes (N = count appends) the [[wall]] array; missing tables are created."""
    if "=" not in text:
        raise ValueError(f"--set {text}: no '='")
    path, raw = text.split("=", 1)
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw
    node, keys = scene, path.split(".")
    for k in keys[:-1]:
        m = WALL.match(k)
        if m:
            walls, n = node.setdefault("wall", []), int(m.group(1))
            if n == len(walls):
                walls.append({})
            node = walls[n]
        else:
            node = node.setdefault(k, {})
    node[keys[-1]] = value


def command_scene(argv, read=read_worktree):
    """The scene a `dem prepare|run SCENE ... --set K=V ...` command runs (argv as a list)."""
    scene = load(argv[2], read)
    for i, a in enumerate(argv):
        if a == "--set":
            apply_set(scene, argv[i + 1])
    return scene


# The [run] keys `dem run --resume` may change (src/run/resume_scene_check.cpp); each is off at 0.
LENGTH_KEYS = ("steps", "time", "max_axial_strain", "max_distortional_strain")


def length_overrides(argv, read=read_worktree):
    """`--set run.KEY=VALUE` of every LENGTH_KEYS value of the command's scene (0: not set)."""
    run = command_scene(argv, read).get("run", {})
    out = []
    for k in LENGTH_KEYS:
        out += ["--set", f"run.{k}={json.dumps(run.get(k, 0))}"]
    return out


def digest(doc):
    canon = json.dumps(doc, sort_keys=True, separators=(",", ":"), ensure_ascii=True)
    return hashlib.sha256(canon.encode()).hexdigest()[:16]


def without_length(scene):
    """The scene with its [run] LENGTH_KEYS left out (in place; returned)."""
    scene["run"] = {k: v for k, v in scene.get("run", {}).items() if k not in LENGTH_KEYS}
    return scene


def fingerprint(argv, read=read_worktree, specimen_fp=None, length=True):
    scene = command_scene(argv, read)
    if not length or argv[1] == "prepare":
        without_length(scene)
    doc = {"scene": scene, "verb": argv[1]}
    if specimen_fp is not None:
        doc["specimen"] = specimen_fp
    return digest(doc)


def job_fingerprints(jobs, read=read_worktree, length=True):
    """{job id: fingerprint} of runner.build_jobs' jobs (cmd, needs: its prepare job); with
    length=False their work fingerprints (a specimen counts with its full fingerprint)."""
    fps = {}

    def fp(j):
        if j not in fps:
            need = jobs[j].get("needs")
            fps[j] = fingerprint(jobs[j]["cmd"], read, fp(need) if need else None)
        return fps[j]
    for j in jobs:
        fp(j)
    if length:
        return fps
    return {j: fingerprint(job["cmd"], read, fps[job["needs"]] if job.get("needs") else None, False)
            for j, job in jobs.items()}
