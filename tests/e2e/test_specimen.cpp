// Specimens and laboratory tests end to end (SPEC 7-9): a prepared 1,000-ball specimen
// meets the preparation criteria; the E1 smoke test is elastic; a specimen written by
// `dem prepare` restarts `dem run` with its bonds.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "e2e/e2e_common.hpp"
#include "output/history_writer.hpp"

namespace dem::e2e {
namespace {

TEST(Specimen, PreparedThousandBallSpecimenMeetsTheCriteria) {
  DEM_REQUIRE_OPENMP();
  const fs::path out = test_dir() / "v11";
  const std::string scene =
      (configs_dir() / "experiments" / "v11_calibrated_uniaxial.toml").string();
  const DemResult r = run_dem({"prepare", scene, "--out", out.string(), "--threads", "1"});
  ASSERT_EQ(r.status, 0) << r.describe();
  ASSERT_TRUE(fs::exists(out / "specimen.h5"));
  const std::string prep = member(read_text_file(out / "summary.json"), "preparation");
  EXPECT_GE(json_number(prep, "min_contacts_per_ball"), 4);
  EXPECT_LT(json_number(prep, "isotropic_stress_Pa"), json_number(prep, "target_stress_Pa"));
  const double phi = json_number(prep, "solid_fraction_spheres");
  EXPECT_GT(phi, 0.60);
  EXPECT_LT(phi, 0.66);
  const std::string all = read_text_file(out / "summary.json");
  EXPECT_GT(json_number(all, "n_particles"), 800);
  EXPECT_GT(json_number(all, "bonds_made"), 1000);
}

// Step 6 with no enlargement rounds allowed: the rattlers left are an error naming the key,
// unless prepare.max_loose_fraction admits them, when the run warns and reports the count.
TEST(Specimen, RattlersLeftAfterTheEnlargementRoundsAreAnErrorOrAReportedWarning) {
  DEM_REQUIRE_OPENMP();
  const fs::path dir = test_dir();
  const std::string scene = (configs_dir() / "smoke" / "e1_smoke.toml").string();
  const DemResult strict = run_dem({"prepare", scene, "--out", (dir / "strict").string(), "--set",
                                    "prepare.max_enlarge_rounds=0", "--threads", "1"});
  EXPECT_NE(strict.status, 0);
  EXPECT_NE(strict.err.find("prepare.max_enlarge_rounds"), std::string::npos) << strict.describe();
  EXPECT_NE(strict.err.find("prepare.max_loose_fraction"), std::string::npos) << strict.describe();
  const DemResult loose = run_dem({"prepare", scene, "--out", (dir / "loose").string(), "--set",
                                   "prepare.max_enlarge_rounds=0", "--set",
                                   "prepare.max_loose_fraction=1", "--threads", "1"});
  ASSERT_EQ(loose.status, 0) << loose.describe();
  EXPECT_NE(loose.out.find("WARNING"), std::string::npos) << loose.describe();
  const std::string prep = member(read_text_file(dir / "loose" / "summary.json"), "preparation");
  EXPECT_GT(json_number(prep, "balls_below_min_contacts"), 0);
  EXPECT_LT(json_number(prep, "min_contacts_per_ball"), 4);
}

TEST(Specimen, ElasticSmokeIsLinearWithAPhysicalPoissonRatio) {
  DEM_REQUIRE_OPENMP();
  const fs::path out = test_dir() / "e1";
  const DemResult r = run_dem({"run", (configs_dir() / "smoke" / "e1_smoke.toml").string(), "--out",
                               out.string(), "--threads", "1"});
  ASSERT_EQ(r.status, 0) << r.describe();
  const std::string moduli = member(read_text_file(out / "summary.json"), "moduli");
  EXPECT_GT(json_number(member(moduli, "stress_fit"), "r2"), 0.99);
  const double nu = json_number(moduli, "poisson");
  EXPECT_GT(nu, 0.0);
  EXPECT_LT(nu, 0.5);
  EXPECT_GT(json_number(moduli, "young_Pa"), 0.0);
  // The mean-field bulk modulus (Eq. 5.15) is reported next to the measured one.
  EXPECT_GT(json_number(moduli, "mean_field_bulk_Pa"), 0.0);
}

TEST(Specimen, PreparedSpecimenRestartsARunWithItsBonds) {
  DEM_REQUIRE_OPENMP();
  const fs::path dir = test_dir();
  const std::string scene = burgers_smoke();
  const DemResult p = run_dem(
      {"prepare", scene, "--out", (dir / "spec").string(), "--set", "bonds.remove_fraction=0"});
  ASSERT_EQ(p.status, 0) << p.describe();
  const double made = json_number(read_text_file(dir / "spec" / "summary.json"), "bonds_made");
  ASSERT_GT(made, 100);
  const DemResult r = run_dem({"run", scene, "--specimen", (dir / "spec" / "specimen.h5").string(),
                               "--out", (dir / "run").string(), "--set", "run.steps=50"});
  ASSERT_EQ(r.status, 0) << r.describe();
  const std::string s = read_text_file(dir / "run" / "summary.json");
  EXPECT_EQ(json_string(s, "specimen_source"), (dir / "spec" / "specimen.h5").string());
  // Every bond comes back; the scene's 20 % removal is then applied to them.
  EXPECT_EQ(json_number(s, "bonds_made"), made);
  EXPECT_EQ(json_number(s, "bonds_removed"), std::round(0.2 * made));
}

// Triaxial creep: the servos hold the confining stress P = q (eta - 1/3) and the deviator q,
// so the measured stress ratio is the requested one.
TEST(Specimen, TriaxialSmokeHoldsTheRequestedStressRatio) {
  DEM_REQUIRE_OPENMP();
  const fs::path out = test_dir() / "t1";
  const DemResult r = run_dem({"run", (configs_dir() / "smoke" / "t1_smoke.toml").string(), "--out",
                               out.string(), "--threads", "1"});
  ASSERT_EQ(r.status, 0) << r.describe();
  const std::string t = member(read_text_file(out / "summary.json"), "triaxial");
  EXPECT_NEAR(json_number(t, "stress_ratio"), 0.6, 0.02 * 0.6);
  EXPECT_NEAR(json_number(t, "deviator_stress_Pa"), 4e5, 0.02 * 4e5);
  EXPECT_NEAR(json_number(t, "confining_stress_Pa") / json_number(t, "target_confining_stress_Pa"),
              1.0, 0.02);
}

// E2 (SPEC 9): the moving top platen carries more than the fixed bottom one by the inertia
// of the sample. Over the second half of the loading to 5 % strain the two differ by under
// 1 % at 0.1 m/s, and the difference grows with the speed (about in proportion: five times
// at ten times the speed is asked for). One prepared specimen for every speed.
TEST(Specimen, PlatenStressDifferenceGrowsWithPlatenSpeed) {
  DEM_REQUIRE_OPENMP();
  const fs::path dir = test_dir();
  const std::string scene = (configs_dir() / "smoke" / "e2_smoke.toml").string();
  const DemResult p =
      run_dem({"prepare", scene, "--out", (dir / "spec").string(), "--threads", "1"});
  ASSERT_EQ(p.status, 0) << p.describe();
  std::vector<double> mean_difference;
  for (const std::string speed : {"0.1", "1", "5"}) {
    const fs::path out = dir / ("v" + speed);
    const DemResult r =
        run_dem({"run", scene, "--specimen", (dir / "spec" / "specimen.h5").string(), "--out",
                 out.string(), "--threads", "1", "--set", "wall[1].velocity=[0,0,-" + speed + "]"});
    ASSERT_EQ(r.status, 0) << r.describe();
    const std::string s = member(read_text_file(out / "summary.json"), "platen_stresses");
    EXPECT_GT(json_number(s, "bottom_Pa"), 0.0) << speed;
    EXPECT_GT(json_number(s, "mean_rows"), 10) << speed;
    if (speed == "0.1") {
      EXPECT_LT(std::abs(json_number(s, "relative_difference")), 0.01);
    }
    mean_difference.push_back(json_number(s, "mean_relative_difference"));
  }
  EXPECT_LT(std::abs(mean_difference[0]), 0.01);
  EXPECT_GT(mean_difference[1], 5 * std::abs(mean_difference[0]));
  EXPECT_GT(mean_difference[2], 5 * mean_difference[1]);
}

// V6 (SPEC 9-10): with modified Burgers contacts the sample first contracts (H < 0, the
// elastic response to the load) and later dilates as the tension side creeps: H against |E|
// falls below zero and then crosses it.
TEST(Specimen, ModifiedBurgersSmokeContractsThenDilates) {
  DEM_REQUIRE_OPENMP();
  const fs::path out = test_dir() / "v6";
  const DemResult r = run_dem({"run", (configs_dir() / "smoke" / "v6_smoke.toml").string(), "--out",
                               out.string(), "--threads", "1"});
  ASSERT_EQ(r.status, 0) << r.describe();
  const std::string h5 = (out / "history.h5").string();
  const std::vector<double> H = HistoryWriter::read_column(h5, "volumetric_strain");
  const std::vector<double> E = HistoryWriter::read_column(h5, "distortional_strain");
  ASSERT_GT(H.size(), 10u);
  const auto lowest = std::min_element(H.begin(), H.end());
  EXPECT_LT(*lowest, -5e-4);                                                 // contraction
  EXPECT_LT(lowest - H.begin(), static_cast<std::ptrdiff_t>(H.size() / 4));  // early
  const auto crossing = std::find_if(lowest, H.end(), [](double h) { return h > 0; });
  ASSERT_NE(crossing, H.end()) << "no dilation: H stays below zero, last " << H.back();
  const std::size_t at = static_cast<std::size_t>(crossing - H.begin());
  EXPECT_GT(std::abs(E[at]), std::abs(E[lowest - H.begin()]));
  EXPECT_GT(H.back(), 0.0);
  const std::string s = member(read_text_file(out / "summary.json"), "dilation_gradient");
  EXPECT_GT(json_number(s, "slope"), 0.0);
}

// summary.json of a run that ended at a failure stop: finished (not an error), for `reason`.
void expect_failure_stop(const std::string& summary, const std::string& reason) {
  EXPECT_EQ(json_string(summary, "status"), "finished");
  EXPECT_EQ(json_string(summary, "stop_reason").rfind(reason, 0), 0u)
      << json_string(summary, "stop_reason");
}

// A runaway strain rate ends the test cleanly (exit 0, the reason recorded), not as an error.
TEST(Specimen, StrainRateFailureEndsTheRunCleanly) {
  const fs::path out = test_dir() / "fail";
  const DemResult r = run_dem({"run", burgers_smoke(), "--out", out.string(), "--set",
                               "run.max_strain_rate=0.5", "--set", "run.failure_window=1"});
  ASSERT_EQ(r.status, 0) << r.describe();
  const std::string s = read_text_file(out / "summary.json");
  expect_failure_stop(s, "failure: axial strain rate");
  // It stopped at the first record above the limit (the rate over one record), long
  // before run.steps.
  EXPECT_LT(json_number(s, "n_steps"), 1000);
  // The same run without the limit goes on to run.steps.
  const DemResult full = run_dem({"run", burgers_smoke(), "--out", (out / "full").string()});
  ASSERT_EQ(full.status, 0) << full.describe();
  EXPECT_EQ(json_number(read_text_file(out / "full" / "summary.json"), "n_steps"), 1000);
}

// With a servo-loaded platen the failure window opens once the load is on (every servo
// target reached once): v1_smoke's loading ramp, faster than 0.05 1/s over its first record,
// is no failure at that limit, while a limit below the creep rate after loading still stops
// the run, once the platen stress has reached its target.
TEST(Specimen, StrainRateFailureJudgesTheCreepNotTheServoLoadingRamp) {
  const fs::path out = test_dir() / "ramp";
  const std::string scene = (configs_dir() / "smoke" / "v1_smoke.toml").string();
  const auto run = [&](const std::string& dir, const std::string& limit) {
    const DemResult r = run_dem({"run", scene, "--out", (out / dir).string(), "--threads", "1",
                                 "--set", "run.max_strain_rate=" + limit});
    EXPECT_EQ(r.status, 0) << r.describe();
    return read_text_file(out / dir / "summary.json");
  };
  const std::string above = run("above", "0.05");
  EXPECT_EQ(json_string(above, "stop_reason").rfind("run.time", 0), 0u)
      << json_string(above, "stop_reason");
  const std::string h5 = (out / "above" / "history.h5").string();
  const std::vector<double> t = HistoryWriter::read_column(h5, "time");
  const std::vector<double> e = HistoryWriter::read_column(h5, "axial_strain");
  ASSERT_GT(t.size(), 2u);
  EXPECT_GT(std::abs(e[1] - e[0]) / (t[1] - t[0]), 0.05);  // what the first-record rule judged

  const std::string below = run("below", "0.002");
  expect_failure_stop(below, "failure: axial strain rate");
  const std::string h5b = (out / "below" / "history.h5").string();
  const std::vector<double> stress = HistoryWriter::read_column(h5b, "walls/top/stress");
  const double target = 4.0e5;  // v1_smoke wall "top" servo_stress
  const auto on = std::find_if(stress.begin(), stress.end(),
                               [&](double s) { return std::abs(s - target) <= 0.05 * target; });
  // the window opens at the first record with the load on, so the stop is a later record
  EXPECT_LT(on - stress.begin() + 1, static_cast<std::ptrdiff_t>(stress.size()));
  EXPECT_GT(on - stress.begin(), 2);  // the ramp took some records (else this tests nothing)
}

// Platens closer than one ball diameter end any run as a failure, with no failure settings.
// The scene's top platen is renamed "cap" and held, and a new "top" platen of almost no
// stiffness (1 mN/m) descends at 5 m/s through the balls, as if the specimen had flowed out
// from under it. Without the stop the run would go on to run.steps with the platens crossed
// and the strain computed from the distance between them.
TEST(Specimen, PlatensCloserThanABallEndTheRunAsACollapse) {
  const fs::path out = test_dir() / "collapse";
  const DemResult r = run_dem({"run", compress_smoke(), "--out", out.string(), "--set",
                               "run.steps=40000", "--set", "run.history_every=20", "--set",
                               "wall[1].name=cap", "--set", "wall[1].velocity=[0, 0, 0]", "--set",
                               "wall[3].name=top", "--set", "wall[3].radius=4e-3", "--set",
                               "wall[3].point=[0, 0, 0.016]", "--set", "wall[3].normal=[0, 0, -1]",
                               "--set", "wall[3].kn=1e-3", "--set", "wall[3].velocity=[0, 0, -5]",
                               // the stiffless platen overlaps the balls by design
                               "--set", "run.max_overlap=0"});
  ASSERT_EQ(r.status, 0) << r.describe();
  const std::string s = read_text_file(out / "summary.json");
  expect_failure_stop(s, "failure: the platens are");
  EXPECT_LT(json_number(s, "n_steps"), 40000);
  // It stopped at the first record with the gap below one diameter (1.88 mm of 16 mm): the
  // axial strain is past -(1 - 1.88/16) but still above -1, the platens not yet crossed.
  const double strain = json_number(member(s, "results"), "axial_strain");
  EXPECT_LT(strain, -(1.0 - 1.88 / 16.0));
  EXPECT_GT(strain, -1.0);
}

}  // namespace
}  // namespace dem::e2e
