// The timestep estimate covers the walls a ball can reach before the next estimate (issue
// 33.1): with contact-level stiffness, ball kn 1e7 and platen kn 1e9, a ball flying between
// two platens got dt from the ball-ball law alone, and every impact multiplied its energy
// (200,000 steps: kinetic energy from 4.6e-6 J to 3.6e3 J, exit 0).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "support/scene_engine.hpp"
#include "verification/verification_table.hpp"

namespace dem {
namespace {

using namespace dem::test;

constexpr double kR = 1e-3, kWallKn = 1e9, kGap = 2e-4, kSpeed = 0.5;

// A ball at kGap from either platen, flying at kSpeed towards the bottom one.
Scene bouncing_scene() {
  Scene s = ball_scene(kR, 1e7, 1e7);
  s.walls.push_back(platen_settings("bottom", {0, 0, 0}, {0, 0, 1}, 5e-3, kWallKn));
  s.walls.push_back(platen_settings("top", {0, 0, 2 * (kR + kGap)}, {0, 0, -1}, 5e-3, kWallKn));
  // Safety 0.3: about 15 steps per impact, so the leapfrog's own restitution error
  // (up to (w dt)^2 / 4 of the energy at each start and end of a contact) stays below 5 %
  // over the two impacts; with the ball-ball step the impacts are unstable (w dt = 2.1).
  s.timestep.safety = 0.3;
  s.run.steps = 70000;
  return s;
}

BallInput bouncing_ball() { return BallInput{{{0, 0, kR + kGap}}, {kR}, {{0, 0, -kSpeed}}}; }

double mass(const Scene& s) {
  return s.material.density * 4.0 / 3.0 * std::numbers::pi * kR * kR * kR;
}

TEST(TimestepWalls, AWallWithinReachLimitsTheStep) {
  const Scene s = bouncing_scene();
  auto e = scene_engine(s, bouncing_ball());
  StageRecords rec;
  const MainStageReport r = run_stage(*e, s, rec);
  // Neither platen is touched at the start; both are within reach (no update_every: the whole
  // stage), the stiffest of them counts with the fresh ball-ball contact of a ball without
  // contacts: t_crit = sqrt(m / (kw + kn + ks)) (before: sqrt(I / (ks R^2)) of that contact).
  record({"timestep_walls", "linear", "platens kn 1e9", 0,
          "t_crit / sqrt(m / (kw + kn + ks)), wall within reach",
          r.timestep.t_crit / std::sqrt(mass(s) / (kWallKn + 2e7)), 1.0, 1e-9});
}

TEST(TimestepWalls, ABallBouncingBetweenStiffPlatensKeepsItsEnergy) {
  const Scene s = bouncing_scene();
  auto e = scene_engine(s, bouncing_ball());
  StageRecords rec;
  try {
    run_stage(*e, s, rec);
  } catch (const UnstableRun& err) {
    FAIL() << "the stage was stopped: " << err.what();
  }
  const double e0 = 0.5 * mass(s) * kSpeed * kSpeed;
  // Impacts at 0.4 ms and 1.2 ms of the 1.56 ms simulated: the ball must bounce, elastic.
  ASSERT_GT(e->time(), 1.3e-3);
  double top = 0;
  for (const Measurements& m : rec.m) top = std::max(top, m.kinetic_energy);
  EXPECT_LT(top, 1.05 * e0) << "initial energy " << e0 << " J";
  record({"timestep_walls", "linear", "platens kn 1e9", kSpeed,
          "kinetic energy after two impacts / before", rec.m.back().kinetic_energy / e0, 1.0,
          0.05});
  record({"timestep_walls", "linear", "platens kn 1e9", kSpeed, "speed after two impacts / before",
          std::abs(e->velocities()[0][2]) / kSpeed, 1.0, 0.025});
}

// Far from every wall and slow: the walls are out of reach and the ball-ball law sets the step
// (the estimate of balls that cannot reach a wall is unchanged).
TEST(TimestepWalls, AWallOutOfReachDoesNotCount) {
  Scene s = bouncing_scene();
  s.run.steps = 10;
  const double gap = 5e-4;  // 2.5 x the neighbour skin of 0.2 mm
  s.walls[1].point = {0, 0, 2 * (kR + gap)};
  auto e = scene_engine(s, BallInput{{{0, 0, kR + gap}}, {kR}, {{0, 0, 0}}});
  StageRecords rec;
  const MainStageReport r = run_stage(*e, s, rec);
  // The ball-ball law's sqrt(m / (kn + ks)) and sqrt(I / (ks R^2)) = sqrt(0.4 m / ks).
  record({"timestep_walls", "linear", "platens kn 1e9", 0,
          "t_crit / sqrt(0.4 m / ks), walls out of reach",
          r.timestep.t_crit / std::sqrt(0.4 * mass(s) / 1e7), 1.0, 1e-9});
}

}  // namespace
}  // namespace dem
