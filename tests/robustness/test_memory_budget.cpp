// Issue 34 defect 9: the memory a scene asks for is estimated before packing (ball count by
// pack.count or Eq. 4.1, bytes per ball of docs/performance.md) and refused, exit 2, above
// the available memory unless --allow-large; beyond 32-bit ball ids always.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include <fmt/format.h>

#include "robustness/robustness_common.hpp"
#include "run/memory_budget.hpp"
#include "scene/load_scene.hpp"

namespace dem::robustness {
namespace {

Scene smoke(const std::vector<std::string>& overrides) {
  return load_scene_file(e2e::compress_smoke(), overrides);
}

// The radius that gives `balls` balls by Eq. 4.1 in the smoke cylinder (8 mm x 16 mm, n = 0.36):
// a consistent pack (solid fraction 0.64), as the scene reader refuses a pack.count that
// cannot fit its region.
std::string radius_for(double balls) {
  const double v = std::numbers::pi * 4e-3 * 4e-3 * 16e-3;
  return fmt::format("material.radius={:.17g}",
                     std::cbrt(3 * v * (1 - 0.36) / (4 * std::numbers::pi * balls)));
}

// Eq. 4.1: N = 3 V (1 - n) / (4 pi R^3) in the 8 mm x 16 mm cylinder at n = 0.36.
TEST(MemoryBudget, EstimateFollowsEquation41AndTheBytesPerBall) {
  const double r = 1e-4, v = std::numbers::pi * 4e-3 * 4e-3 * 16e-3;
  const MemoryEstimate m = estimate_memory(smoke({"material.radius=1e-4"}), 0);
  EXPECT_NEAR(static_cast<double>(m.balls), 3 * v * (1 - 0.36) / (4 * std::numbers::pi * r * r * r),
              1.0);
  EXPECT_EQ(m.bytes_per_ball, 592);
  EXPECT_DOUBLE_EQ(m.bytes, 592.0 * m.balls);
  EXPECT_EQ(estimate_memory(load_scene_file(e2e::burgers_smoke(), {}), 0).bytes_per_ball, 894);
  EXPECT_EQ(estimate_memory(smoke({}), 1234).balls, 1234);  // a specimen's own count
}

TEST(MemoryBudget, AboveTheAvailableMemoryIsRefusedUnlessAllowed) {
  const double available = available_memory_bytes();
  ASSERT_GT(available, 0);
  // Twice the available memory, within the 32-bit ball ids.
  const double balls = std::ceil(2 * available / 592);
  if (balls > 2.1e9) GTEST_SKIP() << "this machine has more memory than 2e9 balls need";
  const Scene big = smoke({radius_for(balls)});
  expect_refused([&] { check_memory_budget(big, 0, false); },
                 {e2e::compress_smoke(), "pack.count", "--allow-large", "GB"});
  EXPECT_NO_THROW(check_memory_budget(big, 0, true));
  EXPECT_NO_THROW(check_memory_budget(smoke({}), 0, false));
}

TEST(MemoryBudget, BeyondThirtyTwoBitBallIdsIsRefusedEvenWhenAllowed) {
  expect_refused([] { check_memory_budget(smoke({radius_for(1e10)}), 0, true); },
                 {"32-bit ball ids"});
}

// From the command line: refused at once with exit 2, before any packing or output (the
// old code packed until memory ran out).
TEST(MemoryBudget, TinyRadiusIsRefusedByTheCliBeforePacking) {
  const fs::path out = e2e::test_dir() / "out";
  const DemResult r = run_dem(
      {"run", e2e::compress_smoke(), "--out", out.string(), "--set", "material.radius=1e-6"});
  EXPECT_EQ(r.status, 2) << r.describe();
  EXPECT_NE(r.err.find("Eq. 4.1"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

// A sweep checks every member before the first one runs.
TEST(MemoryBudget, SweepAboveTheBoundIsRefusedBeforeAnyMember) {
  if (available_memory_bytes() > 1e12) GTEST_SKIP() << "2e9 balls fit this machine";
  const fs::path out = e2e::test_dir() / "sweep";
  const DemResult r = run_dem({"sweep", e2e::compress_smoke(), "--out", out.string(), "--vary",
                               "material.friction=0.3,0.5", "--set", radius_for(2e9)});
  EXPECT_EQ(r.status, 2) << r.describe();
  EXPECT_NE(r.err.find("--allow-large"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace dem::robustness
