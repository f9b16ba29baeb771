// Protocol C1 end to end (SPEC 9): the C1 smoke scene replaces its prepared spheres by
// two-ball clumps, compacts, releases and trims them to H:D = 2:1, bonds them and creeps.
#include <gtest/gtest.h>

#include <cmath>

#include "e2e/e2e_common.hpp"

namespace dem::e2e {
namespace {

std::string c1_smoke() { return (configs_dir() / "smoke" / "c1_smoke.toml").string(); }

TEST(ClumpSpecimen, C1SmokeIsTrimmedToTwoToOneAndReportsItsPacking) {
  DEM_REQUIRE_OPENMP();
  const fs::path out = test_dir() / "c1";
  const DemResult r = run_dem({"run", c1_smoke(), "--out", out.string(), "--threads", "1"});
  ASSERT_EQ(r.status, 0) << r.describe();
  const std::string s = read_text_file(out / "summary.json");
  const auto at = s.find("\"clumps\":");
  ASSERT_NE(at, std::string::npos) << "summary.json has no clumps report";
  const std::string c = s.substr(at);
  EXPECT_NEAR(json_number(c, "height_to_diameter"), 2.0, 0.04);  // within 2 % of 2:1
  EXPECT_GT(json_number(c, "trimmed_clumps"), 0);
  const double clumps = json_number(c, "count");
  EXPECT_GT(clumps, 100);
  EXPECT_EQ(json_number(c, "balls"), 2 * clumps);
  // Solid fraction of the clump unions between the platens, and both coordination numbers.
  const double phi = json_number(c, "solid_fraction");
  EXPECT_GT(phi, 0.45);
  EXPECT_LT(phi, 0.75);
  EXPECT_GT(json_number(c, "clump_coordination_number"), 2.0);
  EXPECT_GT(json_number(c, "ball_coordination_number"), 1.0);
  // Compaction at 20 MPa shortens the loosely settled clump pack.
  EXPECT_GT(json_number(c, "compaction_strain"), 0.01);
  EXPECT_EQ(json_number(s, "n_particles"), 2 * clumps);
}

TEST(ClumpSpecimen, PrepareOfAClumpSceneIsAClearError) {
  const DemResult r = run_dem({"prepare", c1_smoke(), "--out", (test_dir() / "spec").string()});
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("clumps.enabled"), std::string::npos) << r.describe();
}

}  // namespace
}  // namespace dem::e2e
