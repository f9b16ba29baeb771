// Servo control (SPEC 6): a platen driven by v = G (sigma - sigma_req), G = alpha A /
// (kn Nc dt), reaches its target within 1 % and holds it within 1 % without growing
// oscillation; the equilibrium overlap is the closed-form sigma_req A / kn.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "protocol/servo.hpp"
#include "support/physics_setup.hpp"

namespace dem {
namespace {

using namespace dem::testing;

constexpr double kR = 1e-3;

// One ball between a fixed bottom platen and a servo-controlled top platen that starts
// 10 um above it (no contact). Returns the relative stress error of every update.
std::vector<double> run_platen_servo(double target, double alpha, std::int64_t steps,
                                     double* overlap_out = nullptr) {
  const double kw = 2e8, rp = 2 * kR;
  EngineSettings s = plain_settings(1e6, 0, 0);
  s.local_damping = 0.7;  // the ball settles between the platens (quasi-static)
  Engine e(s, BallInput{{{0, 0, kR}}, {kR}},
           {platen("bottom", {0, 0, 0}, {0, 0, 1}, rp, kw),
            platen("top", {0, 0, 2 * kR + 1e-5}, {0, 0, -1}, rp, kw)});
  const double m = ball_mass(kR);
  e.set_timestep(0.2 * std::sqrt(m / kw));
  WallServo servo(e, {{"top", target, alpha, 1.0}});
  std::vector<double> errors;
  for (std::int64_t k = 0; k < steps; ++k) {
    servo.update(e, 1);
    errors.push_back(servo.relative_error());
    e.cycle(1);
  }
  if (overlap_out) *overlap_out = 2 * kR - (e.walls()[1].point[2] - e.walls()[0].point[2]);
  return errors;
}

TEST(Servo, PlatenReachesAndHoldsItsTargetStress) {
  const double target = 1e5;  // Pa on pi (2 mm)^2: 1.26 N
  const std::int64_t steps = 20000;
  double overlap = 0;
  const std::vector<double> err = run_platen_servo(target, 0.5, steps, &overlap);
  std::int64_t reached = -1;
  for (std::int64_t k = 0; k < steps; ++k)
    if (err[k] < 0.01) {
      reached = k;
      break;
    }
  ASSERT_GE(reached, 0) << "never within 1 % (last error " << err.back() << ")";
  ASSERT_LT(reached, steps / 2) << "too slow to converge";
  // Held within 1 % from a short settling window after first reaching it.
  const std::int64_t hold_from = reached + 2000;
  double worst_first = 0, worst_last = 0;
  const std::int64_t mid = (hold_from + steps) / 2;
  for (std::int64_t k = hold_from; k < steps; ++k) {
    EXPECT_LT(err[k], 0.01) << "step " << k;
    (k < mid ? worst_first : worst_last) = std::max(k < mid ? worst_first : worst_last, err[k]);
  }
  EXPECT_LE(worst_last, worst_first + 1e-4) << "oscillation grows";
  // Closed form: both platen contacts carry sigma A, so the total overlap is 2 sigma A / kw.
  const double force = target * std::numbers::pi * 4 * kR * kR;
  EXPECT_NEAR(overlap / (2 * force / 2e8), 1.0, 0.01);
}

TEST(Servo, CylinderMovesOutWhenOverstressed) {
  // A ball overlapping a cylinder of radius 5 R by u: the servo opens it towards sigma_req.
  const double kw = 2e8, u = 2e-6;
  EngineSettings s = plain_settings(1e6, 0, 0);
  Engine e(s, BallInput{{{4 * kR + u, 0, kR}}, {kR}}, {cylinder("lateral", 5 * kR, 2 * kR, kw)});
  e.set_timestep(1e-8);
  e.cycle(1);
  WallServo servo(e, {{"lateral", 0.0, 0.5, 1.0}});
  servo.update(e, 1);
  EXPECT_GT(e.walls()[0].radial_velocity, 0.0);
  // G sigma = alpha A/(kn Nc dt) * kn u / A = alpha u / dt, capped at 1 m/s: 100 m/s -> 1.
  EXPECT_DOUBLE_EQ(e.walls()[0].radial_velocity, 1.0);
  WallServo slow(e, {{"lateral", 0.0, 0.5, 1e3}});
  slow.update(e, 1);
  EXPECT_NEAR(e.walls()[0].radial_velocity, 0.5 * u / 1e-8, 1e-6 * 0.5 * u / 1e-8);
}

}  // namespace
}  // namespace dem
