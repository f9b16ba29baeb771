#!/usr/bin/env python3
"""One-time migration: specimen fingerprints no longer cover the main stage's length and stops.

Usage: migrate_specimen_fingerprints.py --rev REV [--store validation/store/full]
                                        [--out runs/validation-full]

Until 2026-12-24 the fingerprint of a `dem prepare` job covered the [run] keys of
scenes.LENGTH_KEYS, which a specimen does not depend on, so a new stop in a scene made its
specimen, and every run from it, stale. Every entry of STORE/manifest.json that is current
under that definition with the scene files of git revision REV gets the fingerprint of the
present definition from the same files (a run: with its specimen's new fingerprint); so do
the markers (scene_fp, work_fp) of the runs kept at a checkpoint under OUT. An entry or
marker that was stale stays as it is, so running it again changes nothing. Run from the
repository root.
"""
import argparse
import glob
import json
import os
import shlex
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from validation import scenes, store  # noqa: E402
from validation.migrate_fingerprints import git_reader, specimen_job  # noqa: E402


def old_fingerprint(argv, read, specimen_fp=None, length=True):
    """The definition before 2026-12-24: a prepare job's scene with its length keys."""
    scene = scenes.command_scene(argv, read)
    if not length:
        scenes.without_length(scene)
    doc = {"scene": scene, "verb": argv[1]}
    if specimen_fp is not None:
        doc["specimen"] = specimen_fp
    return scenes.digest(doc)


def both(argv, read, jobs):
    """(old, new) fingerprints and (old, new) work fingerprints of one stored command; jobs:
    the store's entries (a run's specimen is its `prepare:KEY` entry's command). None where
    the specimen is not in the store."""
    need = specimen_job(argv)
    specimens = (None, None)
    if need is not None:
        if need not in jobs:
            return None
        prep = shlex.split(jobs[need]["cmd"])
        specimens = (old_fingerprint(prep, read), scenes.fingerprint(prep, read))
    return ((old_fingerprint(argv, read, specimens[0]), scenes.fingerprint(argv, read, specimens[1])),
            (old_fingerprint(argv, read, specimens[0], False),
             scenes.fingerprint(argv, read, specimens[1], length=False)))


def migrate(manifest, markers, read):
    """Re-fingerprints in place what is current under the old definition; returns the count
    of store entries and of markers changed. markers: {path: marker dict}."""
    jobs, entries = manifest.get("jobs", {}), 0
    for e in jobs.values():
        fps = both(shlex.split(e["cmd"]), read, jobs)
        if fps is None:
            continue
        (old, new), _ = fps
        if e.get("scene_fp") == old and old != new:
            e["scene_fp"] = new
            entries += 1
    kept = 0
    for m in markers.values():
        fps = both(shlex.split(m["cmd"]), read, jobs)
        if fps is None:
            continue
        (old, new), (_, work) = fps
        if m.get("scene_fp") == old and (old != new or m.get("work_fp") != work):
            m.update(scene_fp=new, work_fp=work)
            kept += 1
    return entries, kept


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--rev", required=True, help="the revision whose scene files the store is current for")
    p.add_argument("--store", default=store.default_dir("full"))
    p.add_argument("--out", default="runs/validation-full")
    args = p.parse_args(argv)
    manifest = store.load(args.store)
    markers = {}
    for path in glob.glob(os.path.join(args.out, "*", "*.job.json")):
        with open(path) as f:
            markers[path] = json.load(f)
    entries, kept = migrate(manifest, markers, git_reader(args.rev))
    if entries:
        store.save(args.store, manifest)
    for path, m in markers.items():
        with open(path, "w") as f:
            json.dump(m, f, indent=1)
    print(f"{args.store}: {entries} of {len(manifest.get('jobs', {}))} entries and {kept} of "
          f"{len(markers)} markers under {args.out} re-fingerprinted from {args.rev}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
