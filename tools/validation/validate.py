#!/usr/bin/env python3
"""perf/validate: runs the SPEC 9 validation study and writes its report.

Usage: perf/validate [--tier full|quick|smoke] [--out DIR] [--store DIR] [--jobs N] [--threads T]
                     [--only E1,V2,...] [--skip JOB,...] [--max-hours H] [--report-only]
                     [--plan]
                     [--retry-failed] [--dem PATH]

Runs OUT/specimens/* (`dem prepare`) and OUT/<experiment>/<member>/ (`dem run --specimen`)
N at a time with T threads each (default 1; the store does not tell thread counts apart),
skipping what the committed store holds (runner.py, store.py), then writes the report from the store: docs/validation.md + docs/img/validation/
for the committed full-tier store, OUT/validation.md + OUT/img/ for any other. Defaults: OUT
runs/validation-<tier>, store validation/store/<tier>.
"""
import argparse
import os
import shlex
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from validation import report, runner, store, studies  # noqa: E402


def plan(jobs, n_jobs, stored):
    per_exp, total, wall = runner.estimate(jobs, n_jobs)
    left = {j: job for j, job in jobs.items() if j not in stored}
    per_left = runner.estimate(left, n_jobs)[0] if left else {}
    for e in studies.BY_ID:
        if e in per_exp:
            print(f"{e:4s} {per_exp[e] / 3600:6.2f} core-h, {per_left.get(e, 0) / 3600:6.2f} left")
    print(f"total {total / 3600:.2f} core-h, about {wall / 3600:.2f} h on {n_jobs} cores "
          f"(full-size estimates of tools/validation/studies.py; the smoke tier takes far less); "
          f"{len(jobs) - len(left)} of {len(jobs)} jobs in the store, "
          f"{sum(per_left.values()) / 3600:.2f} core-h left (specimens to prepare again not counted)")


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--tier", choices=["full", "quick", "smoke"], default="full")
    p.add_argument("--out", default=None, help="run directories (default runs/validation-TIER)")
    p.add_argument("--store", default=None, help="results store (default validation/store/TIER)")
    p.add_argument("--max-hours", type=float, default=None,
                   help="start no job after H hours of wall time (running ones finish)")
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--threads", type=int, default=1,
                   help="threads per job (results are bit-identical for any count, so jobs the "
                        "store holds stay done): e.g. --jobs 1 --threads 2 for a study's last long job")
    p.add_argument("--only", default="", help="comma-separated experiment ids")
    p.add_argument("--skip", default="",
                   help="comma-separated job ids (as the store manifest names them, e.g. "
                        "prepare:e1_n12000) left for a later session; a skipped preparation "
                        "skips the runs that need it")
    p.add_argument("--report-only", action="store_true")
    p.add_argument("--plan", action="store_true", help="print the jobs' estimated time, run nothing")
    p.add_argument("--retry-failed", action="store_true")
    p.add_argument("--dem", default=os.environ.get("DEM", "build/openmp/bin/dem"))
    args = p.parse_args(argv)
    if args.jobs < 1 or args.threads < 1:
        p.error(f"--jobs and --threads must be at least 1 (got {args.jobs} and {args.threads})")
    only = [s.strip().upper() for s in args.only.split(",") if s.strip()]
    unknown = [e for e in only if e not in studies.BY_ID]
    if unknown:
        p.error(f"unknown experiment(s) {', '.join(unknown)}; known: {', '.join(studies.BY_ID)}")
    out = os.path.normpath(args.out or f"runs/validation-{args.tier}")
    store_dir = args.store or store.default_dir(args.tier)
    dem = os.path.abspath(args.dem)
    jobs = runner.build_jobs(args.tier, only, dem, out, args.threads)
    try:
        jobs = runner.without(jobs, [s.strip() for s in args.skip.split(",") if s.strip()])
    except ValueError as e:
        p.error(f"--skip: {e}")
    if args.plan:
        plan(jobs, args.jobs, {j for j, e in store.current(store.load(store_dir), jobs, out).items()
                               if store.done(e, jobs[j])})
        return 0
    if not args.report_only:
        if not os.access(dem, os.X_OK):
            p.error(f"no dem binary at {dem} (build it, or give --dem / $DEM)")
        say = lambda msg: print(f"[{time.strftime('%H:%M:%S')}] {msg}", flush=True)  # noqa: E731
        info = dict(tier=args.tier, command="perf/validate " + shlex.join(argv))
        try:
            runner.run_jobs(jobs, out, store_dir, dem, args.jobs, args.retry_failed, args.max_hours,
                            info, say)
        except KeyboardInterrupt:
            return 130
    # docs/ holds the report of the committed full store only; any other store's goes to OUT.
    to_docs = args.tier == "full" and os.path.abspath(store_dir) == os.path.abspath(store.default_dir("full"))
    md = "docs/validation.md" if to_docs else os.path.join(out, "validation.md")
    img = "docs/img/validation" if to_docs else os.path.join(out, "img")
    # The report covers the whole tier from the store (experiments not run yet say so), --only or not.
    report.write(store_dir, out, runner.build_jobs(args.tier, [], dem, out), args.tier, md, img)
    print(md)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
