#!/usr/bin/env python3
"""Self-test of the report generator on synthetic run directories (no `dem` needed).

Usage: selftest.py WORK_DIR   (the e2e test Validation.ReportFromSyntheticRuns runs it)

Writes a fake smoke-tier validation into WORK_DIR (summary.json and history.h5 of the
fields the report reads, random but complete), generates WORK_DIR/validation.md and checks
that every experiment has its section, every verdict is decided and every figure exists.
Exit status 0 when all holds, 1 with the failed checks printed.
"""
import json
import os
import re
import sys
import zlib

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from validation import report, runner, studies  # noqa: E402


def fake_run(path, name, rng):
    os.makedirs(path, exist_ok=True)
    t = np.linspace(0, 4, 80)
    e33 = -(1e-3 + 2e-4 * (1 - np.exp(-t)) + rng.uniform(1, 3) * 1e-4 * t)
    e11 = -rng.uniform(0.3, 0.6) * e33
    H, E = 2 * e11 + e33, 2 / 3 * (e33 - e11)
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
    with h5py.File(os.path.join(path, "history.h5"), "w") as h5:
        cols = {"time": t, "axial_strain": e33, "radial_strain": e11, "volumetric_strain": H,
                "distortional_strain": E, "coordination_number": z + 0 * t, "bonds/broken": 3 * t,
                "walls/top/stress": -1e11 * e33, "walls/bottom/stress": -0.99e11 * e33}
        for s in ("lower", "upper"):
            cols[f"spheres/{s}/porosity"] = 0.37 + 0.01 * t
            cols[f"spheres/{s}/coordination_number"] = z + 0.01 * t
        for k, v in cols.items():
            h5[k] = v


def main(argv):
    if len(argv) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    out = argv[0]
    jobs = runner.build_jobs("smoke", [], "dem", out)
    manifest = {"command": "perf/validate --tier smoke", "engine_version": "selftest",
                "sessions": [{"started": "start", "ended": "end", "wall_s": 1.0}], "total_wall_s": 1.0,
                "jobs": {}}
    for j, job in jobs.items():
        rng = np.random.default_rng(zlib.crc32(j.encode()))
        fake_run(job["out"], j, rng)   # specimens too: the report reads their ball count
        manifest["jobs"][j] = dict(job, rc=0, wall_s=1.0)
    runner.save_manifest(out, manifest)
    md = os.path.join(out, "validation.md")
    report.write(out, jobs, "smoke", [], md, os.path.join(out, "img"))
    text = open(md).read()
    fails = [f"no section {e.id}" for e in studies.EXPERIMENTS if f"## {e.id}:" not in text]
    fails += [f"undecided: {line[:120]}" for line in text.splitlines() if "undecided" in line]
    for img in re.findall(r"!\[[^]]*\]\(([^)]+)\)", text):
        if not os.path.isfile(os.path.join(out, img)):
            fails.append(f"missing figure {img}")
    fails += [f"no figure: {line[:100]}" for line in text.splitlines() if line.startswith("*(no figure")]
    for f in fails:
        print(f"selftest: {f}")
    n_fig = len(re.findall(r"!\[", text))
    print(f"selftest: {n_fig} figures, "
          f"{text.count('**holds**') + text.count('**does not hold**')} verdicts, {len(fails)} failures")
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
