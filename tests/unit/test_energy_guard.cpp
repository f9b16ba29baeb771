// KineticEnergyGuard (protocol/energy_guard.hpp): trips on a blow-up, not on a start-up from
// rest, a steady dynamic run or slow growth.
#include <gtest/gtest.h>

#include <algorithm>

#include "protocol/energy_guard.hpp"

namespace dem {
namespace {

TEST(KineticEnergyGuard, TripsWhenKineticEnergyExplodesAboveTheStoredEnergy) {
  KineticEnergyGuard g(100, 10);
  for (int k = 0; k < 30; ++k) ASSERT_FALSE(g.check(1e-6, 1e-2)) << k;  // quasi-static creep
  EXPECT_FALSE(g.check(1e-4, 1e-2));  // 100 x, but still below the stored energy
  const auto msg = g.check(5e-2, 1e-2);
  ASSERT_TRUE(msg);
  EXPECT_NE(msg->find("run.max_kinetic_growth"), std::string::npos) << *msg;
}

TEST(KineticEnergyGuard, IgnoresTheStartFromRestSteadyMotionAndSlowGrowth) {
  KineticEnergyGuard start(100, 10);
  // From rest: 1e-15 J to 1e-3 J in the first records, above the stored energy.
  double ke = 1e-15;
  for (int k = 0; k < 20; ++k, ke = std::min(ke * 100, 1e-3))
    EXPECT_FALSE(start.check(ke, 1e-9)) << k;
  // Free flight (a collision test): kinetic energy far above the stored one, constant.
  KineticEnergyGuard flight(100, 10);
  for (int k = 0; k < 50; ++k) EXPECT_FALSE(flight.check(1.0, 0.0)) << k;
  // Falling under gravity: KE ~ t^2 grows, but not 100 x within ten records after twenty.
  KineticEnergyGuard fall(100, 10);
  for (int k = 1; k < 200; ++k) EXPECT_FALSE(fall.check(double(k) * k, 0.0)) << k;
  // 0 turns the guard off.
  KineticEnergyGuard off(0, 10);
  for (int k = 0; k < 20; ++k) EXPECT_FALSE(off.check(k < 15 ? 1e-9 : 1e3, 0.0));
}

}  // namespace
}  // namespace dem
