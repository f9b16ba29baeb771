// `dem sweep`: the Cartesian product of --vary values, one run directory per member, a
// sweep.csv row per member, one shared specimen when the varied keys allow it, overlay plots;
// a bad value is refused before anything is written.
#include <gtest/gtest.h>

#include <sstream>

#include "e2e/e2e_common.hpp"

namespace dem::e2e {
namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::string v6_smoke() { return (configs_dir() / "smoke" / "v6_smoke.toml").string(); }

TEST(Sweep, CartesianProductFromOneSpecimenWithACsvRowPerMember) {
  const fs::path out = test_dir() / "sweep";
  const DemResult r = run_dem({"sweep", v6_smoke(), "--vary", "material.friction=0.3,0.6", "--vary",
                               "bonds.remove_fraction=0,0.2", "--set", "run.time=0.5", "--out",
                               out.string(), "--threads", "1"});
  ASSERT_EQ(r.status, 0) << r.describe();
  const auto rows = lines_of(read_text_file(out / "sweep.csv"));
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0].rfind("member,material.friction,bonds.remove_fraction,status", 0), 0u);
  const std::string member = "m003_material.friction=0.6__bonds.remove_fraction=0.2";
  EXPECT_EQ(rows[4].rfind(member + ",0.6,0.2,\"finished\",0,", 0), 0u) << rows[4];
  // Friction and bond removal leave the specimen as it is: prepared once, used by all.
  ASSERT_TRUE(fs::exists(out / "specimen" / "specimen.h5"));
  const std::string s = read_text_file(out / member / "summary.json");
  EXPECT_EQ(json_string(s, "specimen_source"), (out / "specimen" / "specimen.h5").string());
  EXPECT_GT(json_number(s, "bonds_removed"), 0);
  for (const char* png : {"axial_strain_vs_time.png", "volumetric_vs_distortional.png"})
    EXPECT_GT(fs::file_size(out / "plots" / png), 5000u) << png;
}

TEST(Sweep, SpecimenKeysPrepareEveryMemberAndBadValuesWriteNothing) {
  const fs::path out = test_dir() / "pack";
  const DemResult r =
      run_dem({"sweep", v6_smoke(), "--vary", "run.seed=1,2", "--set", "prepare.min_contacts=0",
               "--set", "run.time=0.2", "--out", out.string(), "--threads", "1"});
  ASSERT_EQ(r.status, 0) << r.describe();
  EXPECT_FALSE(fs::exists(out / "specimen"));
  EXPECT_EQ(lines_of(read_text_file(out / "sweep.csv")).size(), 3u);
  const fs::path bad = test_dir() / "bad";
  const DemResult b =
      run_dem({"sweep", v6_smoke(), "--vary", "material.friction=0.3,-1", "--out", bad.string()});
  EXPECT_EQ(b.status, 2) << b.describe();
  EXPECT_NE(b.err.find("material.friction"), std::string::npos) << b.err;
  EXPECT_FALSE(fs::exists(bad));
  const DemResult m =
      run_dem({"sweep", v6_smoke(), "--vary", "material.friction", "--out", bad.string()});
  EXPECT_EQ(m.status, 2) << m.describe();
  EXPECT_NE(m.err.find("--vary"), std::string::npos) << m.err;
  EXPECT_FALSE(fs::exists(bad));
}

}  // namespace
}  // namespace dem::e2e
