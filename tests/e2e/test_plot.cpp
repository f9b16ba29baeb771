// `dem plot RUN_DIR` (tools/dem_plot.py): the PNGs of a smoke run exist and are images;
// `dem report RUN_DIR` (tools/dem_report.py): report.md holds the run, scene and results.
#include <gtest/gtest.h>

#include <fstream>

#include "e2e/e2e_common.hpp"

namespace dem::e2e {
namespace {

bool is_png(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  char head[8] = {};
  in.read(head, 8);
  return in && std::string(head, 8) == std::string("\x89PNG\r\n\x1a\n", 8);
}

TEST(DemPlot, SmokeRunMakesNonEmptyPngs) {
  const fs::path dir = test_dir();
  const fs::path out = dir / "run";
  const DemResult r = run_dem({"run", (configs_dir() / "smoke" / "v6_smoke.toml").string(), "--out",
                               out.string(), "--set", "run.time=3.0", "--threads", "1"});
  ASSERT_EQ(r.status, 0) << r.describe();
  const DemResult p = run_dem({"plot", out.string()});
  ASSERT_EQ(p.status, 0) << p.describe();
  for (const char* name :
       {"axial_strain_vs_time.png", "radial_vs_axial_strain.png", "volumetric_vs_distortional.png",
        "stress_vs_strain.png", "coordination_porosity.png"}) {
    const fs::path png = out / "plots" / name;
    ASSERT_TRUE(fs::exists(png)) << png << "\n" << p.describe();
    EXPECT_GT(fs::file_size(png), 5000u) << png;
    EXPECT_TRUE(is_png(png)) << png;
  }
  // --out puts them elsewhere.
  const DemResult q = run_dem({"plot", out.string(), "--out", (dir / "figs").string()});
  ASSERT_EQ(q.status, 0) << q.describe();
  EXPECT_TRUE(is_png(dir / "figs" / "stress_vs_strain.png"));
}

TEST(DemReport, ReportHasTheRunFiguresSceneResultsAndEmbeddedPlots) {
  const fs::path out = test_dir() / "run";
  const DemResult r = run_dem({"run", (configs_dir() / "smoke" / "v6_smoke.toml").string(), "--out",
                               out.string(), "--set", "run.time=1.0", "--threads", "1"});
  ASSERT_EQ(r.status, 0) << r.describe();
  // The run directory keeps the resolved scene, which loads again.
  ASSERT_TRUE(fs::exists(out / "scene.toml"));
  EXPECT_EQ(run_dem({"check", (out / "scene.toml").string()}).status, 0);
  const DemResult p = run_dem({"report", out.string()});
  ASSERT_EQ(p.status, 0) << p.describe();
  const std::string md = read_text_file(out / "report.md");
  for (const char* text : {"# Run report: v6-smoke", "particle-steps per second", "| threads | 1 |",
                           "## Scene", "[contact.burgers.tension]", "## Preparation (SPEC 7)",
                           "`isotropic_stress_Pa`", "## Results", "`dilation_gradient.slope`",
                           "![volumetric_vs_distortional](plots/volumetric_vs_distortional.png)"})
    EXPECT_NE(md.find(text), std::string::npos) << "report.md lacks: " << text;
  EXPECT_TRUE(is_png(out / "plots" / "volumetric_vs_distortional.png"));
  const DemResult missing = run_dem({"report", test_dir().string()});
  EXPECT_EQ(missing.status, 2) << missing.describe();
  EXPECT_NE(missing.err.find("no summary.json"), std::string::npos) << missing.err;
}

TEST(DemPlot, DirectoryWithoutAHistoryExitsTwo) {
  const fs::path dir = test_dir();
  const DemResult p = run_dem({"plot", dir.string()});
  EXPECT_EQ(p.status, 2) << p.describe();
  EXPECT_NE(p.err.find("no history.h5"), std::string::npos) << p.err;
  EXPECT_EQ(run_dem({"plot", (dir / "missing").string()}).status, 2);
}

}  // namespace
}  // namespace dem::e2e
