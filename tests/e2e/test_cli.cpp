// End-to-end tests of the `dem` command line: `dem info` (backends, thread counts), flag
// errors, `dem check` on the shipped scenes and `dem show` round trips.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "e2e/e2e_common.hpp"

namespace dem::e2e {
namespace {

// Tests run under CTest with OMP_NUM_THREADS=2; the default case removes it.
const EnvVar kNoOmpThreads{"OMP_NUM_THREADS", std::nullopt};

// The line "  <backend>: N thread(s)" of `dem info`, or "" when absent.
std::string threads_line(const std::string& info, const std::string& backend) {
  const std::string key = "  " + backend + ": ";
  const auto at = info.find(key);
  if (at == std::string::npos) return "";
  return info.substr(at, info.find('\n', at) - at);
}

TEST(DemInfo, ExitsZeroAndListsTheOpenMPBackend) {
  DEM_REQUIRE_OPENMP();
  const DemResult r = run_dem({"info"}, {kNoOmpThreads});
  ASSERT_EQ(r.status, 0) << r.describe();
  EXPECT_NE(r.out.find("asphalt-dem "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Kokkos "), std::string::npos) << r.out;
  const auto backends = r.out.find("backends: ");
  ASSERT_NE(backends, std::string::npos) << r.out;
  const std::string line = r.out.substr(backends, r.out.find('\n', backends) - backends);
  EXPECT_NE(line.find("openmp"), std::string::npos) << line;
  EXPECT_NE(line.find("serial"), std::string::npos) << line;
  EXPECT_NE(threads_line(r.out, "openmp"), "") << r.out;
  EXPECT_EQ(threads_line(r.out, "serial"), "  serial: 1 thread(s)") << r.out;
  EXPECT_NE(r.out.find("precision: double"), std::string::npos) << r.out;
}

TEST(DemInfo, ThreadsFlagSetsTheOpenMPThreadCount) {
  DEM_REQUIRE_OPENMP();
  const DemResult r = run_dem({"--threads", "2", "info"}, {kNoOmpThreads});
  ASSERT_EQ(r.status, 0) << r.describe();
  EXPECT_EQ(threads_line(r.out, "openmp"), "  openmp: 2 thread(s)") << r.out;
  const DemResult one = run_dem({"--threads", "1", "info"}, {kNoOmpThreads});
  ASSERT_EQ(one.status, 0) << one.describe();
  EXPECT_EQ(threads_line(one.out, "openmp"), "  openmp: 1 thread(s)") << one.out;
}

TEST(DemInfo, OmpNumThreadsIsHonouredAndTheFlagBeatsIt) {
  DEM_REQUIRE_OPENMP();
  const DemResult env1 = run_dem({"info"}, {{"OMP_NUM_THREADS", "1"}});
  ASSERT_EQ(env1.status, 0) << env1.describe();
  EXPECT_EQ(threads_line(env1.out, "openmp"), "  openmp: 1 thread(s)") << env1.out;

  const DemResult env2 = run_dem({"info"}, {{"OMP_NUM_THREADS", "2"}});
  ASSERT_EQ(env2.status, 0) << env2.describe();
  EXPECT_EQ(threads_line(env2.out, "openmp"), "  openmp: 2 thread(s)") << env2.out;

  const DemResult flag = run_dem({"--threads", "2", "info"}, {{"OMP_NUM_THREADS", "1"}});
  ASSERT_EQ(flag.status, 0) << flag.describe();
  EXPECT_EQ(threads_line(flag.out, "openmp"), "  openmp: 2 thread(s)") << flag.out;
}

TEST(DemCli, UnknownFlagExitsTwo) {
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"--no-such-flag", "info"},
           {"run", compress_smoke(), "--no-such-flag"},
           {"check", compress_smoke(), "--bogus=1"},
           {"show", "--frobnicate"},
       }) {
    const DemResult r = run_dem(args);
    EXPECT_EQ(r.status, 2) << r.describe();
    EXPECT_FALSE(r.err.empty() && r.out.empty()) << r.describe();
  }
}

TEST(DemCli, MissingOrBadArgumentsExitTwo) {
  const fs::path dir = test_dir();
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {},                                         // no subcommand
           {"no-such-command"},                        // unknown subcommand
           {"check"},                                  // check needs a scene
           {"check", (dir / "absent.toml").string()},  // missing file
           {"run", (dir / "absent.toml").string(), "--out", (dir / "out").string()},
           {"--threads", "-1", "info"},   // negative thread count
           {"--threads", "two", "info"},  // not a number
       }) {
    const DemResult r = run_dem(args);
    EXPECT_EQ(r.status, 2) << r.describe();
  }
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(DemCli, UnavailableBackendExitsTwoBeforeCreatingOutput) {
  const fs::path out = test_dir() / "out";
  const DemResult r =
      run_dem({"run", compress_smoke(), "--backend", "cuda", "--out", out.string()});
  EXPECT_EQ(r.status, 2) << r.describe();
  EXPECT_NE(r.err.find("cuda"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out)) << "the output directory was created for a rejected run";
}

// Every *.toml under configs/ (the shipped scenes and the smoke scenes).
std::vector<fs::path> shipped_scenes() {
  std::vector<fs::path> scenes;
  for (const auto& e : fs::recursive_directory_iterator(configs_dir()))
    if (e.is_regular_file() && e.path().extension() == ".toml") scenes.push_back(e.path());
  std::sort(scenes.begin(), scenes.end());
  return scenes;
}

TEST(DemCheck, AcceptsEveryShippedScene) {
  const std::vector<fs::path> scenes = shipped_scenes();
  EXPECT_TRUE(std::find(scenes.begin(), scenes.end(), configs_dir() / "default.toml") !=
              scenes.end());
  EXPECT_TRUE(std::find(scenes.begin(), scenes.end(), fs::path(compress_smoke())) != scenes.end());
  EXPECT_TRUE(std::find(scenes.begin(), scenes.end(), fs::path(periodic_smoke())) != scenes.end());
  for (const fs::path& scene : scenes) {
    const DemResult r = run_dem({"check", scene.string()});
    EXPECT_EQ(r.status, 0) << r.describe();
    EXPECT_NE(r.out.find(scene.string() + ": ok"), std::string::npos) << r.describe();
  }
}

TEST(DemCheck, ReportsTheWallCount) {
  const DemResult c = run_dem({"check", compress_smoke()});
  ASSERT_EQ(c.status, 0) << c.describe();
  EXPECT_NE(c.out.find("ok (3 walls)"), std::string::npos) << c.out;
  const DemResult p = run_dem({"check", periodic_smoke()});
  ASSERT_EQ(p.status, 0) << p.describe();
  EXPECT_NE(p.out.find("ok (0 walls)"), std::string::npos) << p.out;
}

// Text after the first line (the first line names the source file).
std::string without_first_line(const std::string& text) {
  const auto nl = text.find('\n');
  return nl == std::string::npos ? "" : text.substr(nl + 1);
}

// `dem show` prints a scene that `dem check` accepts, and showing that again prints the same
// scene (apart from the source named on the first line).
void expect_show_round_trip(const std::vector<std::string>& show_args, const fs::path& dir,
                            const std::string& tag) {
  std::vector<std::string> args{"show"};
  args.insert(args.end(), show_args.begin(), show_args.end());
  const DemResult shown = run_dem(args);
  ASSERT_EQ(shown.status, 0) << shown.describe();
  ASSERT_FALSE(shown.out.empty());
  const fs::path file = dir / (tag + ".toml");
  write_text_file(file, shown.out);

  const DemResult check = run_dem({"check", file.string()});
  EXPECT_EQ(check.status, 0) << check.describe() << "\nshown scene:\n" << shown.out;

  const DemResult again = run_dem({"show", file.string()});
  ASSERT_EQ(again.status, 0) << again.describe();
  EXPECT_EQ(without_first_line(again.out), without_first_line(shown.out)) << tag;
}

TEST(DemShow, PrintsAValidSceneThatShowsTheSameAgain) {
  const fs::path dir = test_dir();
  expect_show_round_trip({}, dir, "embedded");
  expect_show_round_trip({compress_smoke()}, dir, "compress");
  expect_show_round_trip({periodic_smoke()}, dir, "periodic");
  for (const fs::path& scene : shipped_scenes())
    expect_show_round_trip({scene.string()}, dir, "shipped-" + scene.stem().string());
}

TEST(DemShow, AppliesOverrides) {
  const DemResult r = run_dem(
      {"show", compress_smoke(), "--set", "material.friction=0.25", "--set", "run.steps=123"});
  ASSERT_EQ(r.status, 0) << r.describe();
  EXPECT_NE(r.out.find("friction = 0.25 "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("steps = 123 "), std::string::npos) << r.out;
}

TEST(DemShow, WithoutAFileShowsTheEmbeddedDefault) {
  const DemResult embedded = run_dem({"show"});
  ASSERT_EQ(embedded.status, 0) << embedded.describe();
  EXPECT_NE(embedded.out.find("<embedded default>"), std::string::npos) << embedded.out;
  const DemResult file = run_dem({"show", (configs_dir() / "default.toml").string()});
  ASSERT_EQ(file.status, 0) << file.describe();
  // configs/default.toml is the embedded scene.
  EXPECT_EQ(without_first_line(embedded.out), without_first_line(file.out));
}

// `dem show --keys` prints the key tables of docs/scene-reference.md (issue 35 item 4); it
// takes no scene and no overrides.
TEST(DemShow, KeysPrintsTheKeyTablesOfTheReference) {
  const DemResult r = run_dem({"show", "--keys"});
  ASSERT_EQ(r.status, 0) << r.describe();
  EXPECT_EQ(r.out.rfind("<!-- keys: run -->\n| key | type | unit | default | allowed | SPEC |", 0),
            0u)
      << r.out;
  EXPECT_NE(r.out.find("<!-- keys: wall -->"), std::string::npos) << r.out;
  EXPECT_EQ(run_dem({"show", "--keys", compress_smoke()}).status, 2);
  EXPECT_EQ(run_dem({"show", "--keys", "--set", "run.steps=1"}).status, 2);
}

}  // namespace
}  // namespace dem::e2e
