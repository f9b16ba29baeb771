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

// A collapsing specimen: the kinetic energy explodes, but no more than the walls' work
// accounts for; the same numbers with a small budget are a blow-up.
TEST(KineticEnergyGuard, EnergyTheWallsPutInIsNotAnInstability) {
  KineticEnergyGuard collapse(100, 10), blowup(100, 10);
  for (int k = 0; k < 30; ++k) {
    ASSERT_FALSE(collapse.check(1e-6, 2e-3, 6e-3)) << k;
    ASSERT_FALSE(blowup.check(1e-6, 2e-3, 6e-3)) << k;
  }
  EXPECT_FALSE(collapse.check(7e-3, 2e-3, 1.6e-2));  // 9e-3 J held, 1.6e-2 J put in
  const auto msg = blowup.check(7e-3, 2e-3, 6e-3);   // 9e-3 J held, only 6e-3 J put in
  ASSERT_TRUE(msg);
  EXPECT_NE(msg->find("the walls and the initial state put in"), std::string::npos) << *msg;
}

TEST(BoundaryWork, PlatenLoadTimesInwardDisplacementAndCylinderLoadTimesRadiusDecrease) {
  WallState top{"top", kPlaten, {0, 0, 0.01}, {0, 0, -1}};
  WallState lateral{"lateral", kCylinder, {0, 0, 0}, {0, 0, 1}, 0.005, 0.01};
  Engine e(EngineSettings{.skin = 1e-4}, BallInput{{{0, 0, 0.005}}, {1e-3}}, {top, lateral});
  Measurements m;
  m.walls.resize(2);
  BoundaryWork w;
  m.walls[0].normal = 10, m.walls[1].normal = 4;
  w.add(e, m);
  EXPECT_EQ(w.state().net, 0);
  e.walls()[0].point[2] = 0.009;  // the platen moves 1 mm inwards (down) ...
  e.walls()[1].radius = 0.0055;   // ... the cylinder opens by 0.5 mm
  m.walls[0].normal = 30, m.walls[1].normal = 2;
  w.add(e, m);
  // 0.5 (10 + 30) N x 1 mm = 0.02 J on the balls; 0.5 (4 + 2) N x (-0.5 mm) = -1.5e-3 J.
  EXPECT_NEAR(w.state().net, 0.02 - 1.5e-3, 1e-12);
  EXPECT_NEAR(w.state().absolute, 0.02 + 1.5e-3, 1e-12);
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
