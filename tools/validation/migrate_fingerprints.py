#!/usr/bin/env python3
"""One-time migration of a results store made before store entries recorded `scene_fp`.

Usage: migrate_fingerprints.py [--store validation/store/full] [--rev fe1c91d]

Adds to every entry of STORE/manifest.json that lacks `scene_fp` the fingerprint (scenes.py)
of its stored command, from the scene files as they were at git revision REV (the configs the
stored jobs ran; the default fe1c91d is that of validation/store/full). A run from a specimen
takes its `prepare:KEY` entry's fingerprint. Entries that have one are left as they are, so
running it again changes nothing. Run from the repository root.
"""
import argparse
import functools
import os
import shlex
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from validation import scenes, store  # noqa: E402


def git_reader(rev):
    @functools.lru_cache(maxsize=None)
    def read(rel):
        return subprocess.run(["git", "show", f"{rev}:{rel}"], check=True, capture_output=True,
                              cwd=scenes.ROOT).stdout
    return read


def specimen_job(argv):
    """prepare:KEY of a run's `--specimen OUT/specimens/KEY/specimen.h5` (None without one)."""
    if "--specimen" not in argv:
        return None
    return "prepare:" + os.path.basename(os.path.dirname(argv[argv.index("--specimen") + 1]))


def migrate(manifest, read):
    """Adds the missing fingerprints in place; returns how many it added."""
    jobs = manifest.get("jobs", {})
    fps, added = {}, 0

    def fp(j):
        if j not in fps:
            e = jobs[j]
            if e.get("scene_fp"):
                fps[j] = e["scene_fp"]
            else:
                argv = shlex.split(e["cmd"])
                need = specimen_job(argv)
                fps[j] = scenes.fingerprint(argv, read, fp(need) if need else None)
        return fps[j]
    for j, e in jobs.items():
        if not e.get("scene_fp"):
            e["scene_fp"] = fp(j)
            added += 1
    return added


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--store", default=store.default_dir("full"))
    p.add_argument("--rev", default="fe1c91d")
    args = p.parse_args(argv)
    manifest = store.load(args.store)
    n = migrate(manifest, git_reader(args.rev))
    if n:
        store.save(args.store, manifest)
    print(f"{args.store}: {n} of {len(manifest.get('jobs', {}))} entries given a scene_fp from {args.rev}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
