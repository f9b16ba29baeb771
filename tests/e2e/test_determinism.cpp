// End-to-end determinism (ARCHITECTURE.md: results are bit-identical for any thread count
// and backend): the smoke scenes run on the serial backend, on OpenMP with 1 thread and twice
// with 2 threads; every dataset of history.h5 (and breaks.h5, for bonded scenes) must match
// bit for bit across all runs.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "e2e/e2e_common.hpp"
#include "e2e/h5_compare.hpp"
#include "kernels/schedule.hpp"
#include "output/history_writer.hpp"

namespace dem::e2e {
namespace {

using dem::HistoryWriter;

struct Variant {
  std::string tag;
  std::vector<std::string> args;
  std::string backend;  // expected in summary.json
  int threads;          // expected in summary.json
};

const std::vector<Variant> kVariants = {
    {"serial", {"--backend", "serial"}, "serial", 1},
    {"openmp1", {"--backend", "openmp", "--threads", "1"}, "openmp", 1},
    {"openmp2a", {"--backend", "openmp", "--threads", "2"}, "openmp", 2},
    {"openmp2b", {"--backend", "openmp", "--threads", "2"}, "openmp", 2},
};

void expect_same_across_variants(const std::vector<fs::path>& histories);

// `extra`: more arguments for every run; `balls`, when given: the ball count of the first run.
void expect_bit_identical_across_backends(const std::string& scene, const fs::path& dir,
                                          const std::vector<std::string>& extra = {},
                                          int* balls = nullptr) {
  std::vector<fs::path> histories;
  for (const Variant& v : kVariants) {
    const fs::path out = dir / v.tag;
    std::vector<std::string> args{"run", scene, "--out", out.string()};
    args.insert(args.end(), v.args.begin(), v.args.end());
    args.insert(args.end(), extra.begin(), extra.end());
    const DemResult r = run_dem(args);
    ASSERT_EQ(r.status, 0) << r.describe();
    const std::string s = read_text_file(out / "summary.json");
    EXPECT_EQ(json_string(s, "backend"), v.backend) << v.tag;
    EXPECT_EQ(json_number(s, "threads"), v.threads) << v.tag;
    if (balls && histories.empty()) *balls = static_cast<int>(json_number(s, "n_particles"));
    histories.push_back(out);
  }
  for (const char* file : {"history.h5", "breaks.h5"}) {
    if (!fs::exists(histories[0] / file)) continue;
    std::vector<fs::path> files;
    for (const fs::path& h : histories) files.push_back(h / file);
    expect_same_across_variants(files);
  }
}

void expect_same_across_variants(const std::vector<fs::path>& histories) {
  for (std::size_t k = 1; k < histories.size(); ++k)
    expect_same_datasets(histories[0], histories[k], kVariants[0].tag + " vs " + kVariants[k].tag);
}

TEST(Determinism, CompressSmokeIsBitIdenticalAcrossBackendsAndThreads) {
  DEM_REQUIRE_OPENMP();
  expect_bit_identical_across_backends(compress_smoke(), test_dir());
}

TEST(Determinism, PeriodicSmokeIsBitIdenticalAcrossBackendsAndThreads) {
  DEM_REQUIRE_OPENMP();
  expect_bit_identical_across_backends(periodic_smoke(), test_dir());
}

// The Hertz-Mindlin law (friction, restitution damping, walls with their own modulus) on
// 96 placed balls falling into a cylinder.
TEST(Determinism, HertzMindlinPileIsBitIdenticalAcrossBackendsAndThreads) {
  DEM_REQUIRE_OPENMP();
  int balls = 0;
  expect_bit_identical_across_backends((configs_dir() / "smoke" / "hertz_pile.toml").string(),
                                       test_dir(), {}, &balls);
  EXPECT_EQ(balls, 96);
}

// The periodic smoke's box tiled 3 x 3 x 3: enough balls for the per-step kernels to split
// their work by stealing (kernels/schedule.hpp) instead of in static halves.
TEST(Determinism, TiledPeriodicSmokeIsBitIdenticalAcrossBackendsAndThreads) {
  DEM_REQUIRE_OPENMP();
  int balls = 0;
  expect_bit_identical_across_backends(periodic_smoke(), test_dir(), {"--set", "pack.tile=[3,3,3]"},
                                       &balls);
  EXPECT_GE(balls, kStealMinBalls);
}

// Bonded modified-Burgers contacts with the film factor, random strengths, removed bonds and
// progressive breakage (the break log is filled with atomics and sorted afterwards).
TEST(Determinism, BondedBurgersSmokeIsBitIdenticalAcrossBackendsAndThreads) {
  DEM_REQUIRE_OPENMP();
  const fs::path dir = test_dir();
  expect_bit_identical_across_backends(burgers_smoke(), dir);
  const std::vector<double> broken =
      HistoryWriter::read_column((dir / "serial" / "breaks.h5").string(), "time");
  EXPECT_GT(broken.size(), 10u) << "the smoke scene should break bonds";
}

// SPEC 7 preparation (radius reduction, enlargement rounds, bonding, lateral wall removal)
// gives the same specimen on 1 and 2 threads: perf/validate relies on it to run a study's
// last long preparations with --threads 2 next to one-thread jobs in the store. A looser
// equilibrium ratio than the E1 smoke scene's keeps it short (about 300 enlargement rounds).
TEST(Determinism, PreparedSpecimenIsBitIdenticalAcrossThreads) {
  DEM_REQUIRE_OPENMP();
  const fs::path dir = test_dir();
  const std::string scene = (configs_dir() / "smoke" / "e1_smoke.toml").string();
  std::vector<fs::path> specimens;
  for (const char* threads : {"1", "2"}) {
    const fs::path out = dir / (std::string("threads") + threads);
    const DemResult r = run_dem({"prepare", scene, "--out", out.string(), "--threads", threads,
                                 "--set", "prepare.equilibrium_ratio=1e-2"});
    ASSERT_EQ(r.status, 0) << r.describe();
    const std::string prep = member(read_text_file(out / "summary.json"), "preparation");
    EXPECT_GT(json_number(prep, "enlarge_rounds"), 10) << "the test should exercise step 6";
    specimens.push_back(out / "specimen.h5");
  }
  expect_same_datasets(specimens[0], specimens[1], "prepare on 1 vs 2 threads");
}

// Control for the comparisons above: another packing seed gives another history, so a
// comparison that always passes (empty or constant datasets) would be caught here.
TEST(Determinism, AnotherSeedGivesAnotherHistory) {
  const fs::path dir = test_dir();
  ASSERT_EQ(run_dem({"run", compress_smoke(), "--out", (dir / "seed1").string()}).status, 0);
  ASSERT_EQ(
      run_dem({"run", compress_smoke(), "--out", (dir / "seed2").string(), "--set", "run.seed=2"})
          .status,
      0);
  const std::string a = (dir / "seed1" / "history.h5").string();
  const std::string b = (dir / "seed2" / "history.h5").string();
  for (const char* name : {"kinetic_energy", "walls/top/stress", "walls/lateral/force"}) {
    const std::vector<unsigned char> x = raw_dataset(a, name), y = raw_dataset(b, name);
    ASSERT_EQ(x.size(), y.size()) << name;
    ASSERT_FALSE(x.empty()) << name;
    EXPECT_NE(std::memcmp(x.data(), y.data(), x.size()), 0)
        << name << " does not depend on the seed";
  }
}

// A scene printed by `dem show` runs exactly like the file it was printed from.
TEST(Determinism, ShownSceneRunsBitIdentically) {
  DEM_REQUIRE_OPENMP();
  const fs::path dir = test_dir();
  for (const std::string& scene : {compress_smoke(), periodic_smoke()}) {
    const DemResult shown = run_dem({"show", scene});
    ASSERT_EQ(shown.status, 0) << shown.describe();
    const fs::path copy = dir / (fs::path(scene).stem().string() + "_shown.toml");
    write_text_file(copy, shown.out);
    const fs::path a = dir / (copy.stem().string() + "_orig");
    const fs::path b = dir / (copy.stem().string() + "_copy");
    ASSERT_EQ(run_dem({"run", scene, "--out", a.string(), "--threads", "2"}).status, 0);
    ASSERT_EQ(run_dem({"run", copy.string(), "--out", b.string(), "--threads", "2"}).status, 0);
    expect_same_datasets(a / "history.h5", b / "history.h5", scene + ": original vs shown");
  }
}

}  // namespace
}  // namespace dem::e2e
