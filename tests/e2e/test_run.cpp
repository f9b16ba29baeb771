// End-to-end tests of `dem run` on the smoke scenes: exit status, summary.json keys and
// values, the history.h5 datasets (units, row count, monotonic time), `--set` overrides and
// the rejection of an unstable fixed timestep.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "e2e/e2e_common.hpp"
#include "output/history_writer.hpp"

namespace dem::e2e {
namespace {

using dem::HistoryWriter;

DemResult run_scene(const std::string& scene, const fs::path& out,
                    std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"run", scene, "--out", out.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  return run_dem(args);
}

TEST(DemRun, SmokeSceneWritesTheSummary) {
  DEM_REQUIRE_OPENMP();
  const fs::path out = test_dir() / "out";
  const DemResult r = run_scene(compress_smoke(), out, {"--threads", "2"});
  ASSERT_EQ(r.status, 0) << r.describe();
  ASSERT_TRUE(fs::is_regular_file(out / "summary.json")) << r.describe();
  ASSERT_TRUE(fs::is_regular_file(out / "history.h5")) << r.describe();
  const std::string s = read_text_file(out / "summary.json");
  for (const char* key :
       {"engine_version", "kokkos_version", "backend", "threads", "n_particles", "n_steps",
        "timestep_s", "simulated_time_s", "wall_time_s", "particle_steps_per_s", "results"})
    EXPECT_TRUE(json_has_key(s, key)) << "summary.json lacks \"" << key << "\"\n" << s;

  EXPECT_EQ(json_string(s, "backend"), "openmp");
  EXPECT_EQ(json_number(s, "threads"), 2);
  EXPECT_EQ(json_string(s, "status"), "finished");
  EXPECT_EQ(json_number(s, "n_steps"), 600);
  // Porosity 0.36 in an 8 mm x 16 mm cylinder of 0.94 mm balls: N = 3V(1-n)/(4 pi R^3).
  const double n = json_number(s, "n_particles");
  EXPECT_GE(n, 140);
  EXPECT_LE(n, 160);
  const double dt = json_number(s, "timestep_s");
  EXPECT_GT(dt, 0);
  EXPECT_LT(dt, 1e-5);
  EXPECT_NEAR(json_number(s, "simulated_time_s"), 600 * dt, 1e-9 * 600 * dt);
  EXPECT_GT(json_number(s, "wall_time_s"), 0);
  const double pps = json_number(s, "particle_steps_per_s");
  EXPECT_NEAR(pps, n * 600 / json_number(s, "wall_time_s"), 1e-6 * pps);
  EXPECT_NE(s.find("\"lateral\":"), std::string::npos) << s;
  // Memory: 2 int arrays (clump, id -> local map), the 64-bit global id and 21 double arrays
  // per ball (kernels/particles.hpp), and a contact set of a few pairs per ball at a few tens
  // of bytes each.
  EXPECT_EQ(json_number(s, "ball_arrays_bytes"), n * (2 * 4 + 8 + 21 * 8)) << s;
  const double contact_bytes = json_number(s, "contact_bytes");
  EXPECT_GT(contact_bytes, n * 50) << s;
  EXPECT_LT(contact_bytes, n * 2000) << s;
  EXPECT_NEAR(json_number(s, "bytes_per_ball"), (n * 184 + contact_bytes) / n,
              1e-9 * contact_bytes);
  EXPECT_NE(json_string(s, "engine_version"), "");
  EXPECT_NE(r.out.find("summary.json"), std::string::npos) << r.out;
}

// Datasets every history carries, with their units.
const std::vector<std::pair<std::string, std::string>> kCommonColumns = {
    {"time", "s"},           {"step", "1"},
    {"kinetic_energy", "J"}, {"unbalanced_force_ratio", "1"},
    {"contact_count", "1"},  {"coordination_number", "1"},
};

void expect_history(const fs::path& h5, std::int64_t steps, std::int64_t every,
                    const std::vector<std::string>& walls) {
  ASSERT_TRUE(fs::is_regular_file(h5));
  const std::string path = h5.string();
  const std::vector<std::string> datasets = HistoryWriter::list_datasets(path);
  auto has = [&](const std::string& d) {
    return std::find(datasets.begin(), datasets.end(), d) != datasets.end();
  };
  std::vector<std::pair<std::string, std::string>> expected = kCommonColumns;
  for (const std::string& w : walls) {
    expected.emplace_back("walls/" + w + "/position", "m");
    expected.emplace_back("walls/" + w + "/stress", "Pa");
  }
  for (const auto& [name, units] : expected) {
    ASSERT_TRUE(has(name)) << path << " lacks dataset " << name;
    EXPECT_EQ(HistoryWriter::read_units(path, name), units) << name;
  }
  // Every dataset has a non-empty units attribute.
  for (const std::string& d : datasets)
    EXPECT_FALSE(HistoryWriter::read_units(path, d).empty()) << d;

  const std::size_t rows = static_cast<std::size_t>(steps / every + 1);
  const std::vector<double> time = HistoryWriter::read_column(path, "time");
  ASSERT_EQ(time.size(), rows) << "history rows";
  for (std::size_t i = 1; i < time.size(); ++i)
    EXPECT_LT(time[i - 1], time[i]) << "time is not strictly increasing at row " << i;
  const std::vector<std::int64_t> step = HistoryWriter::read_int_column(path, "step");
  ASSERT_EQ(step.size(), rows);
  for (std::size_t i = 1; i < step.size(); ++i) EXPECT_EQ(step[i] - step[i - 1], every) << i;
  EXPECT_EQ(step.back() - step.front(), steps);
  for (const char* col : {"kinetic_energy", "unbalanced_force_ratio", "coordination_number"}) {
    const std::vector<double> v = HistoryWriter::read_column(path, col);
    ASSERT_EQ(v.size(), rows) << col;
    for (double x : v) EXPECT_TRUE(std::isfinite(x) && x >= 0) << col << " = " << x;
  }
  EXPECT_EQ(HistoryWriter::read_int_column(path, "contact_count").size(), rows);
  for (const std::string& w : walls) {
    EXPECT_EQ(HistoryWriter::read_column(path, "walls/" + w + "/position").size(), 3 * rows) << w;
    EXPECT_EQ(HistoryWriter::read_column(path, "walls/" + w + "/stress").size(), rows) << w;
  }
}

TEST(DemRun, SmokeSceneWritesTheHistory) {
  const fs::path out = test_dir() / "out";
  const DemResult r = run_scene(compress_smoke(), out);
  ASSERT_EQ(r.status, 0) << r.describe();
  expect_history(out / "history.h5", 600, 50, {"bottom", "top", "lateral"});
  // The top platen moves down at 0.1 m/s; the bottom one stays put.
  const std::string h5 = (out / "history.h5").string();
  const std::vector<double> time = HistoryWriter::read_column(h5, "time");
  const std::vector<double> top = HistoryWriter::read_column(h5, "walls/top/position");
  const std::vector<double> bottom = HistoryWriter::read_column(h5, "walls/bottom/position");
  const std::size_t last = time.size() - 1;
  EXPECT_NEAR(top[3 * last + 2] - top[2], -0.1 * (time[last] - time[0]), 1e-12);
  EXPECT_EQ(bottom[3 * last + 2], bottom[2]);
  EXPECT_FALSE(HistoryWriter::read_string_attribute(h5, "engine_version").empty());
}

TEST(DemRun, PeriodicSmokeSceneRuns) {
  const fs::path out = test_dir() / "out";
  const DemResult r = run_scene(periodic_smoke(), out);
  ASSERT_EQ(r.status, 0) << r.describe();
  const std::string s = read_text_file(out / "summary.json");
  EXPECT_EQ(json_string(s, "status"), "finished");
  EXPECT_EQ(json_number(s, "n_steps"), 500);
  // Porosity 0.36 in a 10.3 mm cube: about 200 balls.
  EXPECT_NEAR(json_number(s, "n_particles"), 200, 10);
  expect_history(out / "history.h5", 500, 50, {});
  // The box shortens along z at 0.05 1/s; x and y are held.
  const std::string h5 = (out / "history.h5").string();
  const std::vector<double> len = HistoryWriter::read_column(h5, "box/length");
  const std::vector<double> time = HistoryWriter::read_column(h5, "time");
  ASSERT_EQ(len.size(), 3 * time.size());
  const std::size_t last = time.size() - 1;
  EXPECT_EQ(len[3 * last + 0], len[0]);
  EXPECT_EQ(len[3 * last + 1], len[1]);
  EXPECT_LT(len[3 * last + 2], len[2]);
  EXPECT_NEAR(len[3 * last + 2] / len[2], std::exp(-0.05 * (time[last] - time[0])), 1e-9);
}

TEST(DemRun, SetOverridesStepsAndHistoryInterval) {
  const fs::path out = test_dir() / "out";
  const DemResult r =
      run_scene(compress_smoke(), out, {"--set", "run.steps=100", "--set", "run.history_every=10"});
  ASSERT_EQ(r.status, 0) << r.describe();
  expect_history(out / "history.h5", 100, 10, {"bottom", "top", "lateral"});
  EXPECT_EQ(json_number(read_text_file(out / "summary.json"), "n_steps"), 100);
}

TEST(DemRun, HistoryEveryNotDividingStepsRecordsTheLastStep) {
  const fs::path out = test_dir() / "out";
  const DemResult r =
      run_scene(compress_smoke(), out, {"--set", "run.steps=105", "--set", "run.history_every=10"});
  ASSERT_EQ(r.status, 0) << r.describe();
  const std::vector<std::int64_t> step =
      HistoryWriter::read_int_column((out / "history.h5").string(), "step");
  ASSERT_EQ(step.size(), 12u);  // 0, 10, ..., 100 and the final 105
  EXPECT_EQ(step.back() - step.front(), 105);
}

TEST(DemRun, RunIntoAnExistingDirectoryReplacesTheOutput) {
  const fs::path out = test_dir() / "out";
  ASSERT_EQ(run_scene(compress_smoke(), out, {"--set", "run.steps=50"}).status, 0);
  const DemResult r =
      run_scene(compress_smoke(), out, {"--set", "run.steps=100", "--set", "run.history_every=10"});
  ASSERT_EQ(r.status, 0) << r.describe();
  EXPECT_EQ(HistoryWriter::read_column((out / "history.h5").string(), "time").size(), 11u);
}

TEST(DemRun, OutputPathThatIsAFileFails) {
  const fs::path dir = test_dir();
  write_text_file(dir / "file", "not a directory");
  const DemResult r = run_scene(compress_smoke(), dir / "file");
  EXPECT_NE(r.status, 0) << r.describe();
  EXPECT_NE(r.err.find("not a directory"), std::string::npos) << r.describe();
}

TEST(DemRun, FixedTimestepAboveTheCriticalStepIsRejected) {
  const fs::path dir = test_dir();
  const std::string text = replace_once(read_text_file(compress_smoke()), "[timestep]\n",
                                        "[timestep]\nfixed = 1.0e-3             # s\n");
  const fs::path scene = dir / "fixed_dt.toml";
  write_text_file(scene, text);
  ASSERT_EQ(run_dem({"check", scene.string()}).status, 0);  // valid as a scene

  const DemResult r = run_scene(scene.string(), dir / "out");
  EXPECT_NE(r.status, 0) << r.describe();
  EXPECT_LT(r.status, 128) << "killed by a signal\n" << r.describe();
  EXPECT_NE(r.err.find("timestep.fixed"), std::string::npos) << r.describe();
  EXPECT_EQ(r.out.find("finished:"), std::string::npos) << r.describe();

  // The same through an override.
  const DemResult set = run_scene(compress_smoke(), dir / "out2", {"--set", "timestep.fixed=1e-3"});
  EXPECT_NE(set.status, 0) << set.describe();
  EXPECT_NE(set.err.find("timestep.fixed"), std::string::npos) << set.describe();
}

TEST(DemRun, FixedTimestepBelowTheCriticalStepIsUsed) {
  const fs::path out = test_dir() / "out";
  const DemResult r =
      run_scene(compress_smoke(), out, {"--set", "timestep.fixed=1e-7", "--set", "run.steps=100"});
  ASSERT_EQ(r.status, 0) << r.describe();
  const std::string s = read_text_file(out / "summary.json");
  EXPECT_EQ(json_number(s, "timestep_s"), 1e-7);
  const std::vector<double> dt =
      HistoryWriter::read_column((out / "history.h5").string(), "timestep");
  for (double x : dt) EXPECT_EQ(x, 1e-7);
}

}  // namespace
}  // namespace dem::e2e
