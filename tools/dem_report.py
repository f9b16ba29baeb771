#!/usr/bin/env python3
"""report.md of one run directory (summary.json, history.h5 and the figures of dem_plot.py).

Usage: dem_report.py RUN_DIR   (`dem report RUN_DIR` calls this)

Writes RUN_DIR/report.md: the run's figures (engine and Kokkos versions, backend, threads,
balls, steps, timestep, simulated and wall time, particle-steps per second, stop reason),
the scene (the resolved scene as `dem show` prints it, when the run directory has it), the
packing, preparation, clump and contact reports, every result of summary.json `results`,
and the PNGs of dem_plot.py (made into RUN_DIR/plots) embedded.
"""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dem_plot  # noqa: E402

RUN_FIGURES = [
    ("engine_version", "engine version", ""),
    ("kokkos_version", "Kokkos", ""),
    ("backend", "backend", ""),
    ("threads", "threads", ""),
    ("scene", "scene", ""),
    ("n_particles", "balls", ""),
    ("n_steps", "steps (main stage)", ""),
    ("timestep_s", "timestep", "s"),
    ("simulated_time_s", "simulated time", "s"),
    ("wall_time_s", "wall time (main stage)", "s"),
    ("total_wall_time_s", "wall time (whole run)", "s"),
    ("particle_steps_per_s", "particle-steps per second", "1/s"),
    ("status", "status", ""),
    ("stop_reason", "stop reason", ""),
    ("specimen_source", "specimen", ""),
]


def fmt(value):
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, list):
        return "[" + ", ".join(fmt(v) for v in value) + "]"
    return str(value)


def flatten(prefix, value, rows):
    """Nested dictionaries become rows of dotted keys."""
    if isinstance(value, dict):
        for k, v in value.items():
            flatten(f"{prefix}.{k}" if prefix else k, v, rows)
    else:
        rows.append((prefix, value))
    return rows


def table(rows, head=("key", "value")):
    out = [f"| {head[0]} | {head[1]} |", "|---|---|"]
    out += [f"| `{k}` | {fmt(v)} |" for k, v in rows]
    return "\n".join(out)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir")
    args = parser.parse_args(argv)
    summary_path = os.path.join(args.run_dir, "summary.json")
    if not os.path.isfile(summary_path):
        print(f"dem report: no summary.json in '{args.run_dir}' (expected a `dem run` output)",
              file=sys.stderr)
        return 2
    with open(summary_path) as f:
        summary = json.load(f)
    status = dem_plot.main([args.run_dir]) if os.path.isfile(
        os.path.join(args.run_dir, "history.h5")) else None
    name = summary.get("run_name", os.path.basename(os.path.normpath(args.run_dir)))
    lines = [f"# Run report: {name}", ""]
    lines += ["## Run", "", "| quantity | value |", "|---|---|"]
    for key, label, unit in RUN_FIGURES:
        if key in summary:
            lines.append(f"| {label}{' (' + unit + ')' if unit else ''} | {fmt(summary[key])} |")
    lines.append("")
    scene_path = os.path.join(args.run_dir, "scene.toml")
    if os.path.isfile(scene_path):
        with open(scene_path) as f:
            lines += ["## Scene", "", "```toml", f.read().rstrip(), "```", ""]
    for key, title in [("pack", "Packing"), ("preparation", "Preparation (SPEC 7)"),
                       ("clumps", "Clump specimen (C1)"), ("contacts", "Contact model")]:
        if isinstance(summary.get(key), dict):
            lines += [f"## {title}", "", table(flatten("", summary[key], [])), ""]
    results = summary.get("results")
    if isinstance(results, dict):
        lines += ["## Results (summary.json `results`)", "", table(flatten("", results, [])), ""]
    plots = os.path.join(args.run_dir, "plots")
    if status == 0 and os.path.isdir(plots):
        lines += ["## Figures", ""]
        for png in sorted(os.listdir(plots)):
            if png.endswith(".png"):
                lines += [f"![{png[:-4]}](plots/{png})", ""]
    elif status is None:
        lines += ["No history.h5 in the run directory: no figures.", ""]
    out = os.path.join(args.run_dir, "report.md")
    tmp = out + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(lines))
    os.replace(tmp, out)
    print(f"report: {out}")
    return 0 if status in (0, None) else status


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
