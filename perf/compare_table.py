#!/usr/bin/env python3
"""Markdown table of perf/compare_lammps.sh results: medians over the repetitions.

usage: compare_table.py compare.csv [more.csv ...] [--prepare prepare.csv] [--best]

Several compare.csv files are pooled (their rounds count separately). --best adds a table of
the best round per configuration (the machine's noise only ever slows a run down).
"""
import csv
import statistics as st
import sys

ORDER = {"1k": 0, "10k": 1, "100k": 2, "1M": 3}


def mpps(v):
    return f"{v / 1e6:.2f}M" if v == v else "-"


def main():
    args = sys.argv[1:]
    prepare = None
    best = "--best" in args
    args = [a for a in args if a != "--best"]
    if "--prepare" in args:
        i = args.index("--prepare")
        prepare = args[i + 1]
        del args[i:i + 2]
    elif len(args) == 2 and "prepare" in args[1]:  # old form: compare.csv prepare.csv
        prepare = args.pop()
    rows = []
    for f, path in enumerate(args):
        for r in csv.DictReader(open(path)):
            r["rep"] = f"{f}:{r['rep']}"
            rows.append(r)
    # One row per (configuration, repetition): its first quiet attempt, else its last attempt
    # (then the configuration is flagged with * in the table).
    attempts = {}
    for r in rows:
        key = (r["label"], r["code"], r["build"], int(r["threads"]), r["rep"])
        attempts.setdefault(key, []).append(r)
    groups, noisy = {}, set()
    for key, rs in attempts.items():
        quiet = [r for r in rs if r.get("noisy", "0") == "0"]
        pick = quiet[0] if quiet else rs[-1]
        if not quiet:
            noisy.add(key[:4])
        groups.setdefault(key[:4], []).append(pick)
    rows = [r for g in groups.values() for r in g]

    agg = st.median

    def med(label, code, build, threads, field="pps"):
        g = groups.get((label, code, build, threads))
        return agg(float(x[field]) for x in g) if g else float("nan")

    def spread(label, code, build, threads):
        g = groups.get((label, code, build, threads))
        flag = "*" if (label, code, build, threads) in noisy else ""
        if not g or len(g) < 2:
            return flag
        p = [float(x["pps"]) for x in g]
        return f"{flag} ({min(p) / 1e6:.2f}-{max(p) / 1e6:.2f})"

    labels = sorted({r["label"] for r in rows}, key=lambda s: ORDER.get(s, 99))
    print_table(rows, groups, noisy, labels, med, spread, "median")
    if best:
        agg = max
        print()
        print_table(rows, groups, noisy, labels, med, lambda *a: "", "best")
    foreign = [float(r["foreign_cpu_s"]) / max(float(r["wall_s"]), 1e-9) for r in rows
               if r.get("foreign_cpu_s")]
    if foreign:
        print(f"\nCPU used by other processes during the runs used here, in cores: median "
              f"{st.median(foreign):.3f}, max {max(foreign):.3f}"
              + (" (* = no quiet attempt for some repetition)" if noisy else "") + ".")
    n_all = sum(len(v) for v in attempts.values())
    print(f"{len(rows)} runs used out of {n_all} attempts.")
    if prepare:
        print_prepare(prepare)


def print_table(rows, groups, noisy, labels, med, spread, how):
    reps = max((len(g) for g in groups.values()), default=0)
    have_b1 = any(k[1:] == ("ours", "baseline", 1) for k in groups)
    cols = ["N", "ours 1T"] + (["ours 1T baseline"] if have_b1 else []) + [
        "ours 2T", "ours 2T baseline", "LAMMPS 1 rank", "LAMMPS 2 ranks",
        "ours 2T / LAMMPS 2 (native)", "ours 2T / LAMMPS 2 (baseline)",
        "ours 1T / LAMMPS 1", "contacts/ball ours", "contacts/ball LAMMPS"]
    if how == "median":
        print(f"Particle-steps per second, median of {reps} rounds (min-max), round-robin.\n")
    else:
        print(f"Particle-steps per second, best of {reps} rounds; ratios of the best.\n")
    print("| " + " | ".join(cols) + " |")
    print("|" + "---|" * len(cols))
    for lab in labels:
        n = next(int(r["N"]) for r in rows if r["label"] == lab)
        o1 = med(lab, "ours", "native", 1)
        o2 = med(lab, "ours", "native", 2)
        b2 = med(lab, "ours", "baseline", 2)
        l1 = med(lab, "lammps", "-", 1)
        l2 = med(lab, "lammps", "-", 2)
        z_ours = st.median(float(r["contacts_per_ball"]) for r in rows
                           if r["label"] == lab and r["code"] == "ours")
        z_lmp = [float(r["contacts_per_ball"]) for r in rows
                 if r["label"] == lab and r["code"] == "lammps"]
        cells = [f"{n:,}", mpps(o1) + spread(lab, "ours", "native", 1)]
        if have_b1:
            cells.append(mpps(med(lab, "ours", "baseline", 1)) + spread(lab, "ours", "baseline", 1))
        cells += [mpps(o2) + spread(lab, "ours", "native", 2),
                  mpps(b2) + spread(lab, "ours", "baseline", 2),
                  mpps(l1) + spread(lab, "lammps", "-", 1),
                  mpps(l2) + spread(lab, "lammps", "-", 2),
                  f"{o2 / l2:.2f}", f"{b2 / l2:.2f}", f"{o1 / l1:.2f}",
                  f"{z_ours:.2f}", f"{st.median(z_lmp):.2f}" if z_lmp else "-"]
        print("| " + " | ".join(cells) + " |")


def print_prepare(path):
    try:
        prep = {}
        for r in csv.DictReader(open(path)):
            prep[r["label"]] = r  # the last preparation of each size
    except FileNotFoundError:
        return
    if prep:
        print("\nPack preparation (dem_bench: random_pack + grow_and_settle incl. tiling), "
              "last run per size:\n")
        print("| N | threads | seconds | solid fraction | coordination |")
        print("|---|---|---|---|---|")
        for lab in sorted(prep, key=lambda s: ORDER.get(s, 99)):
            r = prep[lab]
            print(f"| {int(r['N']):,} | {r['threads']} | {float(r['prepare_s']):.1f} | "
                  f"{r['solid_fraction']} | {r['coordination']} |")


if __name__ == "__main__":
    main()
