"""docs/verification.md from one run of the verification suite (perf/verify).

Runs dem_verification_tests with DEM_VERIFICATION_OUT set: every compared quantity becomes a
CSV row (tests/verification/verification_table.hpp: measured, expected, tolerance, regime;
expected NaN where no closed form exists). Writes one table per test with its verdicts, the
figures of the swept tests (measured points against the closed forms) and the GoogleTest
results, with the command, commit and machine that produced them.
"""
import argparse
import csv
import glob
import json
import math
import os
import platform
import subprocess
import sys
import tempfile
from collections import defaultdict

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# test id -> (title, scene, swept input, what the closed form is)
TESTS = {
    "chung_ooi_1": ("Chung & Ooi test 1: elastic normal impact of two glass spheres",
                    "chung_ooi_1_sphere_sphere.toml", "impact speed (m/s)",
                    "Hertz: largest overlap (15 m* v^2 / (16 E* sqrt R*))^(2/5) and duration "
                    "2.8683 (m*^2 / (R* E*^2 v))^(1/5) to 1 %, rebound speed to 0.1 %"),
    "chung_ooi_2": ("Chung & Ooi test 2: elastic normal impact of a sphere on a plane "
                    "(aluminium alloy on the same alloy, magnesium alloy on a rigid plane)",
                    "chung_ooi_2_sphere_wall.toml", "impact speed (m/s)", "as test 1"),
    "chung_ooi_3": ("Chung & Ooi test 3: normal impact on a rigid plane at 3.9 m/s over "
                    "restitution coefficients", "chung_ooi_3_restitution.toml",
                    "restitution coefficient e", "rebound / impact speed = e, to 0.5 % of e"),
    "chung_ooi_4": ("Chung & Ooi test 4: oblique impact on a rigid plane at 3.9 m/s over "
                    "incident angles (aluminium oxide, mu 0.092, e 0.98)",
                    "chung_ooi_4_oblique_angle.toml", "incident angle from the normal (deg)",
                    "rigid-body theory where the contact slides throughout"),
    "chung_ooi_5": ("Chung & Ooi test 5: oblique impact on a rigid plane at vn = 5 m/s over "
                    "tangential speeds (steel, polyethylene, mu 0.3, e 1)",
                    "chung_ooi_5_oblique_tangential.toml", "vt / (mu vn)",
                    "rigid-body theory where the contact slides throughout"),
    "chung_ooi_6": ("Chung & Ooi test 6: spinning sphere on a rigid plane at vn = 0.2 m/s "
                    "(aluminium alloy, nylon, mu 0.4, e 0.5)", "chung_ooi_6_spin_wall.toml",
                    "initial spin (rad/s)", "rigid-body theory where the contact slides throughout"),
    "chung_ooi_7": ("Chung & Ooi test 7: two spinning spheres, head on at 0.2 m/s each "
                    "(aluminium alloy, copper, mu 0.4, e 0.5)", "chung_ooi_7_spin_spheres.toml",
                    "initial spin of each ball (rad/s)",
                    "rigid-body theory where the contact slides throughout"),
    "chung_ooi_8": ("Chung & Ooi test 8: oblique impact of two spheres at 0.2 m/s normal speed "
                    "each over tangential speeds (aluminium alloy, nylon, mu 0.4, e 0.5)",
                    "chung_ooi_8_oblique_spheres.toml", "tangential speed of each ball (m/s)",
                    "rigid-body theory where the contact slides throughout"),
    "linear_normal_wall": ("Linear law: normal impact on a plane (tests 2 and 3's geometry)",
                           "linear_sphere_wall.toml", "impact speed (m/s)",
                           "duration pi sqrt(m*/kn), overlap v sqrt(m*/kn) to 1 %, rebound 0.1 %"),
    "linear_normal_pair": ("Linear law: head-on impact of two spheres (test 1's geometry)",
                           "linear_sphere_sphere.toml", "approach speed (m/s)", "as above"),
    "linear_restitution": ("Linear law: restitution of the normal dashpot (test 3's)",
                           "linear_sphere_wall.toml", "contact.normal_damping zeta",
                           "e = exp(-zeta pi / sqrt(1 - zeta^2)) to 0.5 %"),
    "damped_impact": ("Linear law: restitution of the second-order normal dashpot at 50 steps "
                      "per contact, platen and pair (issue 33, defects 4 and 5)",
                      "(in the test: tests/verification/test_damped_impact.cpp)",
                      "contact.normal_damping zeta",
                      "e = exp(-zeta pi / sqrt(1 - zeta^2)) to 0.5 %"),
    "conserved_energy": ("Linear law: the leapfrog's conserved energy of a two-ball impact "
                         "(issue 33, defect 3)", "(in the test: tests/verification/"
                         "test_conserved_energy.cpp)", "-",
                         "constant to rounding in contact; within 2 (w dt)^2 / 4 overall"),
    "energy_guard_steps": ("Linear law: the energy guard on a stable impact and on a blow-up "
                           "(issue 33, defects 2 and 3)", "(in the test: tests/verification/"
                           "test_energy_guard_steps.cpp)", "-",
                           "stable: within 0.5 % of E0; blow-up stopped within 100 steps"),
    "timestep_walls": ("Linear law: the timestep covers walls within reach (issue 33, defect 1)",
                       "(in the test: tests/verification/test_timestep_walls.cpp)", "-",
                       "t_crit of the closed form to 1e-9; an elastic ball between stiff platens "
                       "keeps its energy to 5 %"),
    "linear_oblique_wall": ("Linear law, ks = 2/7 kn: oblique impact on a plane (tests 4, 5)",
                            "linear_sphere_wall.toml", "slip s0 / (mu vn)",
                            "sticking (s0 <= 3.5 mu vn: slip reverses) and sliding closed forms"),
    "linear_spin_wall": ("Linear law, ks = 2/7 kn: spinning sphere on a plane (test 6)",
                         "linear_sphere_wall.toml", "slip R w / (mu vn)", "as above"),
    "linear_oblique_pair": ("Linear law, ks = 2/7 kn: oblique impact of two spheres (test 8)",
                            "linear_sphere_sphere.toml", "slip 2 vt / (mu vn)", "as above"),
    "linear_spin_pair": ("Linear law, ks = 2/7 kn: two spinning spheres (test 7)",
                         "linear_sphere_sphere.toml", "slip 2 R w / (mu vn)", "as above"),
}


def fnum(v):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "-"
    return f"{v:.6g}"


def cpu_model():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.machine()


def run_suite(binary, out_dir):
    env = dict(os.environ, DEM_VERIFICATION_OUT=out_dir, OMP_NUM_THREADS="1")
    result_json = os.path.join(out_dir, "gtest.json")
    cmd = [binary, f"--gtest_output=json:{result_json}"]
    proc = subprocess.run(cmd, env=env, capture_output=True, text=True)
    results = json.load(open(result_json)) if os.path.exists(result_json) else {}
    return proc.returncode, results


def read_rows(out_dir):
    rows = defaultdict(list)
    for path in sorted(glob.glob(os.path.join(out_dir, "*.csv"))):
        for r in csv.DictReader(open(path)):
            for k in ("x", "measured", "expected", "tolerance"):
                r[k] = float(r[k])
            r["asserted"] = not math.isnan(r["expected"])
            r["holds"] = (not r["asserted"]) or abs(r["measured"] - r["expected"]) <= r["tolerance"]
            rows[r["test"]].append(r)
    return rows


def table(rows):
    out = ["| material | x | quantity | measured | closed form | tolerance | regime | verdict |",
           "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        verdict = ("holds" if r["holds"] else "**fails**") if r["asserted"] else "recorded"
        out.append(f"| {r['material']} | {r['x']:.4g} | {r['quantity']} | {fnum(r['measured'])} "
                   f"| {fnum(r['expected'])} | {fnum(r['tolerance'] if r['asserted'] else None)} "
                   f"| {r['regime'] or '-'} | {verdict} |")
    return out


def figure(test, rows, img_dir, xlabel):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    quantities = [q for q in dict.fromkeys(r["quantity"] for r in rows)]
    fig, axes = plt.subplots(1, len(quantities), figsize=(4.2 * len(quantities), 3.4))
    axes = [axes] if len(quantities) == 1 else axes
    for ax, q in zip(axes, quantities):
        for mat in dict.fromkeys(r["material"] for r in rows):
            sel = [r for r in rows if r["quantity"] == q and r["material"] == mat]
            line, = ax.plot([r["x"] for r in sel], [r["measured"] for r in sel], "o", ms=4,
                            label=f"{mat}, engine")
            for k, regime in enumerate(dict.fromkeys(r["regime"] for r in sel if r["asserted"])):
                th = [r for r in sel if r["asserted"] and r["regime"] == regime]
                ax.plot([r["x"] for r in th], [r["expected"] for r in th], "-",
                        color=line.get_color(), lw=1,
                        label=f"{mat}, closed form" if k == 0 else None)
        ax.ticklabel_format(axis="y", useOffset=False)
        ax.set_xlabel(xlabel)
        ax.set_title(q, fontsize=9)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    path = os.path.join(img_dir, f"{test}.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tests", default=os.path.join(ROOT, "build/openmp/bin/dem_verification_tests"))
    ap.add_argument("--out", default=os.path.join(ROOT, "docs/verification.md"))
    a = ap.parse_args()
    img_dir = os.path.join(os.path.dirname(a.out), "img", "verification")
    os.makedirs(img_dir, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        rc, results = run_suite(a.tests, tmp)
        rows = read_rows(tmp)
    commit = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"],
                            capture_output=True, text=True).stdout.strip()
    dirty = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "--untracked-files=no"],
                           capture_output=True, text=True).stdout.strip()
    asserted = sum(r["asserted"] for rs in rows.values() for r in rs)
    failed = sum(r["asserted"] and not r["holds"] for rs in rows.values() for r in rs)
    md = ["# Verification: single-particle impacts with known answers", "",
          "Generated by `perf/verify` (tools/verification/report.py) from one run of "
          "`dem_verification_tests` (CTest label `verification`, in CI); do not edit by hand.",
          f"Commit {commit}{' (with uncommitted changes)' if dirty else ''}, "
          f"{cpu_model()}, serial backend. "
          f"{asserted} compared quantities, {failed} outside their tolerance; "
          f"GoogleTest exit status {rc}.", "",
          "Each test runs its scene file from `configs/verification/` as `dem run` builds it, "
          "with the swept input as `--set` overrides (for example "
          "`--set 'ball[0].velocity=[1.95,0,-3.3775]'`), and compares the rebound with a closed "
          "form of the scene's own values; nothing is tuned per test. Tolerances are stated "
          "once in the test sources: normal quantities 1 % (durations are counted in whole "
          "steps), restitution 0.5 %, the tangential velocity change and the spin after an "
          "oblique impact 1 % of the closed-form tangential impulse J (the spin's interval is "
          "widened by U_max / 2R, the range of the engine's lever arm R - U/2 against the rigid "
          "sphere's R). Rows marked *recorded* have no closed form (Hertz-Mindlin below gross "
          "sliding, linear springs between the sticking and sliding limits) and are shown "
          "in the figures only.", "",
          "Closed forms of the oblique impacts (tests/verification/rigid_body_impact.hpp): "
          "normal impulse P = m_n (1 + e) vn (m_n = m at a wall, m/2 for two equal balls); the "
          "contact slides throughout when the initial slip |s0| >= 7/2 mu (1 + e) vn, and then "
          "J = -mu P sign(s0), dv_t = J/m, R dw = 5/2 J/m (Chung & Ooi 2011; Maw, Barber & "
          "Fawcett 1976). With linear springs and ks / kn = 2/7 the tangential and normal "
          "oscillations share one frequency, and for |s0| <= 7/2 mu vn (e = 1) the contact "
          "sticks throughout and its slip reverses: J = -4/7 s0 m_n.", ""]
    md += ["## GoogleTest results", "", "| test | status | time |", "|---|---|---|"]
    for suite in results.get("testsuites", []):
        for t in suite.get("testsuite", []):
            status = "failed" if t.get("failures") else "passed"
            md.append(f"| {suite['name']}.{t['name']} | {status} | {t.get('time', '')} |")
    md.append("")
    for test, (title, scene, xlabel, closed) in TESTS.items():
        rs = rows.get(test)
        if not rs:
            md += [f"## {title}", "", f"No rows recorded (scene `{scene}`).", ""]
            continue
        where = scene if scene.startswith("(") else f"Scene `configs/verification/{scene}`"
        md += [f"## {title}", "", f"{where}; swept: {xlabel}; "
               f"compared with: {closed}.", ""]
        if len({r['x'] for r in rs}) > 2:
            path = figure(test, rs, img_dir, xlabel)
            md += [f"![{test}](img/verification/{os.path.basename(path)})", ""]
        md += table(rs) + [""]
    with open(a.out, "w") as f:
        f.write("\n".join(md))
    print(f"{a.out}: {asserted} compared, {failed} outside tolerance, gtest exit {rc}")
    return 1 if (rc or failed) else 0


if __name__ == "__main__":
    sys.exit(main())
