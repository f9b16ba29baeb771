// Extreme parameters (issue "stability suite"): every run either finishes with bounded,
// finite outputs or is stopped by the stability guard (exit 3) with its documented message.
// None may crash, hang (each run has the ctest timeout) or write NaN. Reduced sizes; the 1e6
// ball member runs at 1e4 balls here (perf/ measures the full size).
#include <gtest/gtest.h>

#include <cmath>

#include "e2e/e2e_common.hpp"
#include "output/history_writer.hpp"

namespace dem::e2e {
namespace {

enum class Expect { finish, guard_stop, either };

// Every history column of `dir` is finite, and summary.json names a status.
void expect_finite_outputs(const fs::path& dir) {
  const std::string h5 = (dir / "history.h5").string();
  ASSERT_TRUE(fs::exists(h5)) << h5;
  for (const std::string& col : HistoryWriter::list_datasets(h5)) {
    std::vector<double> v;
    try {
      v = HistoryWriter::read_column(h5, col);
    } catch (const std::exception&) {
      continue;  // an integer column
    }
    for (std::size_t k = 0; k < v.size(); ++k)
      ASSERT_TRUE(std::isfinite(v[k])) << col << "[" << k << "] = " << v[k] << " in " << h5;
  }
  const std::string s = read_text_file(dir / "summary.json");
  EXPECT_NE(s.find("\"status\""), std::string::npos);
}

// Runs `scene` with `sets` and checks the outcome; returns the summary text.
std::string run_extreme(const std::string& scene, const std::vector<std::string>& sets,
                        Expect expect, const std::string& guard_phrase = {}) {
  const fs::path out = test_dir() / "run";
  std::vector<std::string> args{"run", scene, "--out", out.string(), "--threads", "1"};
  for (const std::string& s : sets) args.insert(args.end(), {"--set", s});
  const DemResult r = run_dem(args);
  EXPECT_TRUE(r.status == 0 || r.status == 3) << r.describe();
  if (expect == Expect::finish) EXPECT_EQ(r.status, 0) << r.describe();
  if (expect == Expect::guard_stop) EXPECT_EQ(r.status, 3) << r.describe();
  if (r.status == 3) {
    // The guard's message: the quantity and the key to change.
    EXPECT_NE(r.err.find("dem: "), std::string::npos) << r.err;
    if (!guard_phrase.empty()) EXPECT_NE(r.err.find(guard_phrase), std::string::npos) << r.err;
    EXPECT_TRUE(r.err.find("timestep.") != std::string::npos ||
                r.err.find("run.max_") != std::string::npos ||
                r.err.find("material.") != std::string::npos)
        << "no key to change in: " << r.err;
  }
  if (r.status == 0 || r.status == 3) expect_finite_outputs(out);
  return fs::exists(out / "summary.json") ? read_text_file(out / "summary.json") : "";
}

double results_number(const std::string& summary, const std::string& key) {
  return json_number(member(summary, "results"), key);
}

// Bonded linear contacts with a tensile stiffness 1/200 of the compressive one.
TEST(Extremes, CompressionToTensionStiffnessRatio200) {
  const std::string s = run_extreme(compress_smoke(),
                                    {"bonds.enabled=true", "bonds.normal_strength=1e9",
                                     "bonds.shear_strength=1e9", "material.kt=1.0e5"},
                                    Expect::finish);
  EXPECT_LT(std::abs(results_number(s, "axial_strain")), 0.1);
}

// SPEC 4 density scaling to 2.63e8 kg/m^3 on the modified-Burgers creep smoke.
TEST(Extremes, DensityScaledTo263e8) {
  const std::string s =
      run_extreme(burgers_smoke(), {"material.density_scale=1e5"}, Expect::either);
  if (!s.empty() && json_string(s, "status") == "finished")
    EXPECT_LT(std::abs(results_number(s, "axial_strain")), 1.0);
}

// 0.95 finishes. At 0.05 the packing's fixed step counts (pack.grow_steps, settle_steps)
// span 16 x less time: the balls are still overlapping when the main stage starts, and the
// overlap check stops the run; with 16 x the packing steps it finishes.
TEST(Extremes, TimestepFractionsOfCritical) {
  const std::string fast = run_extreme(compress_smoke(), {"timestep.safety=0.95"}, Expect::finish);
  EXPECT_LT(std::abs(results_number(fast, "axial_strain")), 0.1);
  run_extreme(compress_smoke(), {"timestep.safety=0.05"}, Expect::guard_stop,
              "overlap beyond run.max_overlap");
  const std::string slow = run_extreme(compress_smoke(),
                                       {"timestep.safety=0.05", "pack.grow_steps=19200",
                                        "pack.settle_steps=19200", "run.steps=9600"},
                                       Expect::finish);
  EXPECT_LT(std::abs(results_number(slow, "axial_strain")), 0.1);
}

// The smoke's Burgers dashpots (Table 6.3: cm 4.5e6, ck 3.5e6 N s/m) scaled by 1e-6.
const std::vector<std::string> kTinyViscosities = {
    "contact.burgers.tension.cm=4.5", "contact.burgers.tension.ck=3.5",
    "contact.burgers.shear.cm=4.5", "contact.burgers.shear.ck=3.5"};

// Viscosities 1e-6 x the table: dt K/C far beyond the accurate range, stopped at the start.
TEST(Extremes, BurgersViscositiesAMillionTimesSmallerAreStopped) {
  run_extreme(burgers_smoke(), kTinyViscosities, Expect::guard_stop,
              "Burgers step beyond the accurate range");
}

// The same stopped scene runs on with run.guard = "warn", its warning kept in summary.json.
TEST(Extremes, GuardWarnGoesOnAndKeepsTheWarning) {
  std::vector<std::string> sets = kTinyViscosities;
  sets.push_back("run.guard=\"warn\"");
  const std::string s = run_extreme(burgers_smoke(), sets, Expect::either);
  ASSERT_FALSE(s.empty());
  EXPECT_NE(s.find("Burgers step beyond the accurate range"), std::string::npos) << s;
}

// Viscosities 1e6 x the table: an almost elastic contact, finishes.
TEST(Extremes, BurgersViscositiesAMillionTimesLarger) {
  const std::string s =
      run_extreme(burgers_smoke(),
                  {"contact.burgers.tension.cm=4.5e12", "contact.burgers.tension.ck=3.5e12",
                   "contact.burgers.shear.cm=4.5e12", "contact.burgers.shear.ck=3.5e12"},
                  Expect::finish);
  EXPECT_LT(std::abs(results_number(s, "axial_strain")), 0.5);
}

TEST(Extremes, ZeroShearStiffness) {
  run_extreme(compress_smoke(), {"material.ks=0"}, Expect::finish);
}

TEST(Extremes, BondStrengthZeroAndInfinite) {
  const std::string weak = run_extreme(burgers_smoke(),
                                       {"bonds.normal_strength=0", "bonds.normal_strength_sd=0",
                                        "bonds.shear_strength=0", "bonds.shear_strength_sd=0"},
                                       Expect::either);
  const std::string strong = run_extreme(burgers_smoke(),
                                         {"bonds.normal_strength=inf", "bonds.normal_strength_sd=0",
                                          "bonds.shear_strength=inf", "bonds.shear_strength_sd=0"},
                                         Expect::finish);
  EXPECT_EQ(results_number(strong, "bonds_broken"), 0.0);
}

TEST(Extremes, SingleBallAndTwoBalls) {
  for (const char* count : {"1", "2"}) {
    SCOPED_TRACE(count);
    const std::string s =
        run_extreme(compress_smoke(), {std::string("pack.count=") + count}, Expect::finish);
    EXPECT_EQ(json_number(s, "n_particles"), std::stod(count));
  }
}

// 1e4 balls: a periodic pack tiled 4 x 4 x 4 (the 1e6 member: perf/).
TEST(Extremes, TenThousandBallsByTiling) {
  const std::string s =
      run_extreme(periodic_smoke(), {"pack.tile=[4, 4, 4]", "run.steps=50"}, Expect::finish);
  EXPECT_GT(json_number(s, "n_particles"), 5000);
}

// The top platen driven at 5 m/s into the linear smoke pack: the first balls it meets are
// pushed a quarter of their radius into it before they can move away.
TEST(Extremes, WallsMovingAtFiveMetresPerSecondAreStoppedAtTheOverlapLimit) {
  run_extreme(compress_smoke(), {"wall[1].velocity=[0, 0, -5]", "run.steps=3000"},
              Expect::guard_stop, "overlap beyond run.max_overlap = 0.25");
}

}  // namespace
}  // namespace dem::e2e
