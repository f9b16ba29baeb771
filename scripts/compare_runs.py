#!/usr/bin/env python3
"""Are two run directories (or two trees of them) the same results, bit for bit?

Usage: scripts/compare_runs.py A B

Compares every history.h5, breaks.h5, specimen.h5 and summary.json under A with its
counterpart under B (same relative path): every dataset's shape, type and bytes (NaN equal
to NaN of the same bits) and every attribute (one that holds a JSON object, such as a
specimen's preparation summary, value by value), and every summary value, except what states
the build or the clock rather than the result: engine_version, kokkos_version, the backend
and thread count (results are bit-identical across them), wall times,
rates per second, content_hash / hashed_attributes (they cover engine_version), and the
run directory's own paths. A file present on one side only is a difference. Exit status 0:
identical; 1: differences (listed); 2: usage. For a change that must leave every result
identical (issue 35): scripts/smoke_results.sh writes the smoke scenes' results of one
`dem` into a tree; run it with the engine before and after, then compare the two trees.
"""
import json
import os
import sys

import h5py
import numpy as np

FILES = ("history.h5", "breaks.h5", "specimen.h5", "summary.json")
VOLATILE_ATTRS = {"engine_version", "content_hash", "hashed_attributes"}


def volatile_key(key):
    k = key.lower()
    return (k in ("engine_version", "kokkos_version", "threads", "backend", "out", "run_dir",
                  "started", "ended")
            or "wall_time" in k or "wall_s" in k or k.endswith("_per_s") or "per_second" in k
            or k.endswith("_date"))


def attr_value(v):
    if isinstance(v, bytes):
        return v.decode(errors="replace")
    if isinstance(v, np.ndarray):
        return v.tobytes()
    return v


def json_object(v):
    """v parsed as a JSON object (a summary kept in an attribute), else None."""
    if not isinstance(v, str) or not v.lstrip().startswith("{"):
        return None
    try:
        parsed = json.loads(v)
    except ValueError:
        return None
    return parsed if isinstance(parsed, dict) else None


def compare_h5(a, b, rel, out):
    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        def attrs(obj, name, x, y):
            for k in sorted(set(x.attrs) | set(y.attrs)):
                if k in VOLATILE_ATTRS:
                    continue
                if k not in x.attrs or k not in y.attrs:
                    out.append(f"{rel}:{name} attribute {k} on one side only")
                else:
                    va, vb = attr_value(x.attrs[k]), attr_value(y.attrs[k])
                    ja, jb = json_object(va), json_object(vb)
                    if ja is not None and jb is not None:  # e.g. a specimen's preparation
                        compare_json(ja, jb, f"{rel}:{name} attribute {k}", out)
                    elif va != vb:
                        out.append(f"{rel}:{name} attribute {k} differs")
        attrs(None, "/", fa, fb)
        names_a, names_b = [], []
        fa.visit(names_a.append)
        fb.visit(names_b.append)
        for n in sorted(set(names_a) | set(names_b)):
            if n not in fa or n not in fb:
                out.append(f"{rel}:{n} on one side only")
                continue
            x, y = fa[n], fb[n]
            if isinstance(x, h5py.Dataset) != isinstance(y, h5py.Dataset):
                out.append(f"{rel}:{n} is a dataset on one side only")
                continue
            attrs(None, n, x, y)
            if not isinstance(x, h5py.Dataset):
                continue
            if x.shape != y.shape or x.dtype != y.dtype:
                out.append(f"{rel}:{n} shape/type {x.shape} {x.dtype} vs {y.shape} {y.dtype}")
                continue
            va, vb = np.asarray(x[()]), np.asarray(y[()])
            if va.tobytes() != vb.tobytes():
                diff = np.count_nonzero(va.view(np.uint8) != vb.view(np.uint8))
                out.append(f"{rel}:{n} differs ({diff} bytes of {va.nbytes})")


def compare_json(a, b, rel, out, path=""):
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if volatile_key(k):
                continue
            if k not in a or k not in b:
                out.append(f"{rel}:{path}{k} on one side only")
            else:
                compare_json(a[k], b[k], rel, out, f"{path}{k}.")
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            out.append(f"{rel}:{path[:-1]} has {len(a)} vs {len(b)} entries")
        for i, (x, y) in enumerate(zip(a, b)):
            compare_json(x, y, rel, out, f"{path}{i}.")
    elif type(a) is not type(b) or a != b:
        if not (isinstance(a, float) and isinstance(b, float) and np.isnan(a) and np.isnan(b)):
            out.append(f"{rel}:{path[:-1]}: {a!r} vs {b!r}")


def result_files(root):
    found = set()
    for d, _, files in os.walk(root):
        for f in files:
            if f in FILES:
                found.add(os.path.relpath(os.path.join(d, f), root))
    return found


def main(argv):
    if len(argv) != 3 or not all(os.path.isdir(p) for p in argv[1:]):
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    a, b = argv[1], argv[2]
    fa, fb = result_files(a), result_files(b)
    out = [f"{rel} on one side only" for rel in sorted(fa ^ fb)]
    for rel in sorted(fa & fb):
        pa, pb = os.path.join(a, rel), os.path.join(b, rel)
        if rel.endswith(".json"):
            compare_json(json.load(open(pa)), json.load(open(pb)), rel, out)
        else:
            compare_h5(pa, pb, rel, out)
    for line in out:
        print(line)
    print(f"compare_runs: {len(fa & fb)} files compared, {len(out)} differences")
    return 1 if out else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
