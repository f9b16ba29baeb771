// `dem tradeoff`: one varied key, the most accurate member as reference, tradeoff.csv with
// speed-up and errors, the error-against-speed-up PNG; bad flags are refused before any run.
#include <gtest/gtest.h>

#include <map>
#include <sstream>

#include "e2e/e2e_common.hpp"

namespace dem::e2e {
namespace {

// tradeoff.csv as one map per member (no quoted commas in these scenes' values).
std::vector<std::map<std::string, std::string>> read_rows(const fs::path& csv) {
  std::istringstream in(read_text_file(csv));
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::istringstream l(line);
    for (std::string c; std::getline(l, c, ',');) cells.push_back(c);
    if (line.back() == ',') cells.push_back("");
    if (header.empty()) {
      header = cells;
      continue;
    }
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < header.size() && k < cells.size(); ++k) row[header[k]] = cells[k];
    rows.push_back(row);
  }
  return rows;
}

double as_number(const std::string& cell) { return cell.empty() ? -1.0 : std::stod(cell); }

// Density scaling of the modified-Burgers smoke creep: the smallest scale is the reference,
// the larger ones take sqrt(10) fewer steps per decade and drift from it.
TEST(Tradeoff, DensityScalingAgainstTheSmallestScale) {
  const fs::path out = test_dir() / "density";
  const DemResult r = run_dem({"tradeoff", (configs_dir() / "smoke" / "v6_smoke.toml").string(),
                               "--vary", "material.density_scale=1e6,1e5", "--set", "run.time=0.5",
                               "--out", out.string(), "--threads", "1"});
  ASSERT_EQ(r.status, 0) << r.describe();
  EXPECT_NE(r.out.find("against the reference material.density_scale = 1e5"), std::string::npos)
      << r.out;
  const auto rows = read_rows(out / "tradeoff.csv");
  ASSERT_EQ(rows.size(), 2u);
  const auto& fast = rows[0];
  const auto& ref = rows[1];
  EXPECT_EQ(ref.at("reference"), "1");
  EXPECT_EQ(fast.at("reference"), "0");
  EXPECT_EQ(as_number(ref.at("axial_strain_rel_l2")), 0.0);
  EXPECT_EQ(as_number(ref.at("speed_up")), 1.0);
  EXPECT_NEAR(as_number(ref.at("n_steps")) / as_number(fast.at("n_steps")), std::sqrt(10.0), 0.1);
  EXPECT_GT(as_number(fast.at("axial_strain_rel_l2")), 1e-3);
  EXPECT_GT(as_number(fast.at("radial_strain_rel_l2")), 1e-3);
  EXPECT_GE(as_number(fast.at("axial_strain_rel_max")), as_number(fast.at("axial_strain_rel_l2")));
  EXPECT_GT(as_number(fast.at("particle_steps_per_s")), 0.0);
  EXPECT_GT(as_number(fast.at("peak_unbalanced_force_ratio")), 0.0);
  EXPECT_GT(fs::file_size(out / "tradeoff.png"), 5000u);
}

// An elastic scene: E and nu errors of a coarser timestep against the finer one, from one
// specimen (the timestep does not change it).
TEST(Tradeoff, ElasticModuliErrorsOfTheTimestepFraction) {
  const fs::path out = test_dir() / "timestep";
  const DemResult r =
      run_dem({"tradeoff", (configs_dir() / "smoke" / "e1_smoke.toml").string(), "--vary",
               "timestep.safety=0.9,0.3", "--out", out.string(), "--threads", "1"});
  ASSERT_EQ(r.status, 0) << r.describe();
  ASSERT_TRUE(fs::exists(out / "specimen" / "specimen.h5"));
  const auto rows = read_rows(out / "tradeoff.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].at("reference"), "1");
  EXPECT_EQ(as_number(rows[1].at("young_rel_error")), 0.0);
  const double e_err = std::abs(as_number(rows[0].at("young_rel_error")));
  const double nu_err = std::abs(as_number(rows[0].at("poisson_rel_error")));
  EXPECT_GT(e_err + nu_err, 0.0);  // a different timestep is not bit-identical
  EXPECT_LT(e_err, 0.05);          // but the quasi-static moduli barely move
  EXPECT_LT(nu_err, 0.05);
  EXPECT_GT(as_number(rows[0].at("speed_up")), 1.5);  // three times fewer steps
}

// run.precision: the float member runs in dem-float (the sibling of dem), from the specimen
// the double engine prepared; its strains stay close to the double reference but are not
// bit-identical, and `dem run` of a float scene continues in dem-float.
TEST(Tradeoff, FloatAgainstDoublePrecision) {
  const std::string scene = (configs_dir() / "smoke" / "v6_smoke.toml").string();
  const fs::path dir = test_dir();  // fresh at each call: once
  const fs::path out = dir / "precision";
  const DemResult r = run_dem({"tradeoff", scene, "--vary", "run.precision=\"float\",\"double\"",
                               "--set", "run.time=0.5", "--out", out.string(), "--threads", "1"});
  ASSERT_EQ(r.status, 0) << r.describe();
  EXPECT_NE(r.out.find("against the reference run.precision = \"double\""), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("dem-float"), std::string::npos) << r.out;
  const auto rows = read_rows(out / "tradeoff.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].at("reference"), "1");
  const double l2 = as_number(rows[0].at("axial_strain_rel_l2"));
  EXPECT_GT(l2, 0.0);   // float is not double
  EXPECT_LT(l2, 0.05);  // but follows it
  EXPECT_EQ(rows[0].at("n_steps"), rows[1].at("n_steps"));
  EXPECT_NE(read_text_file(out / rows[0].at("member") / "summary.json").find("\"float\""),
            std::string::npos);

  // `dem run` of a float scene continues in dem-float, from the double engine's specimen; the
  // float engine does not prepare one (src/run/precision.hpp), and says how to get one.
  const std::string specimen = (out / "specimen" / "specimen.h5").string();
  const fs::path single = dir / "precision_run";
  const DemResult run =
      run_dem({"run", scene, "--set", "run.precision=\"float\"", "--set", "run.time=0.05",
               "--specimen", specimen, "--out", single.string(), "--threads", "1"});
  ASSERT_EQ(run.status, 0) << run.describe();
  EXPECT_NE(run.err.find("continuing in"), std::string::npos) << run.err;
  EXPECT_NE(read_text_file(single / "summary.json").find("\"float\""), std::string::npos);
  const fs::path refused = dir / "precision_refused";
  const DemResult no_specimen = run_dem({"run", scene, "--set", "run.precision=\"float\"", "--out",
                                         refused.string(), "--threads", "1"});
  EXPECT_EQ(no_specimen.status, 2) << no_specimen.describe();
  EXPECT_NE(no_specimen.err.find("dem prepare SCENE --out S"), std::string::npos)
      << no_specimen.err;
  EXPECT_FALSE(fs::exists(refused));
}

TEST(Tradeoff, BadFlagsWriteNothing) {
  const std::string scene = (configs_dir() / "smoke" / "v6_smoke.toml").string();
  const fs::path out = test_dir() / "bad";
  const DemResult no_default =
      run_dem({"tradeoff", scene, "--vary", "material.friction=0.3,0.6", "--out", out.string()});
  EXPECT_EQ(no_default.status, 2) << no_default.describe();
  EXPECT_NE(no_default.err.find("--reference"), std::string::npos) << no_default.err;
  const DemResult not_a_value = run_dem({"tradeoff", scene, "--vary", "material.friction=0.3,0.6",
                                         "--reference", "0.5", "--out", out.string()});
  EXPECT_EQ(not_a_value.status, 2) << not_a_value.describe();
  EXPECT_NE(not_a_value.err.find("'0.5' is not one of the --vary values"), std::string::npos)
      << not_a_value.err;
  const DemResult one_value =
      run_dem({"tradeoff", scene, "--vary", "timestep.safety=0.5", "--out", out.string()});
  EXPECT_EQ(one_value.status, 2) << one_value.describe();
  EXPECT_NE(one_value.err.find("at least two values"), std::string::npos) << one_value.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace dem::e2e
