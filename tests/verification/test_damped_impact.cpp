// Damped normal impacts (issue 33.4, 33.5) against the linear damped oscillator: a contact of
// stiffness K, effective mass m and dashpot 2 zeta sqrt(m K) releases after half a damped
// period with the restitution e = exp(-zeta pi / sqrt(1 - zeta^2)) (the force may turn
// attractive before U = 0: the full linear oscillator, as the law computes it).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "support/scene_engine.hpp"
#include "verification/verification_table.hpp"

namespace dem {
namespace {

using namespace dem::test;

constexpr double kR = 1e-3;

double restitution(double zeta) {
  return std::exp(-zeta * std::numbers::pi / std::sqrt(1.0 - zeta * zeta));
}

// Contact duration pi / w_d of the damped oscillator.
double contact_time(double k, double m_eff, double zeta) {
  return std::numbers::pi / (std::sqrt(k / m_eff) * std::sqrt(1.0 - zeta * zeta));
}

double ball_mass(const Scene& s) {
  return s.material.density * 4.0 / 3.0 * std::numbers::pi * kR * kR * kR;
}

// Rebound speed / impact speed of a ball hitting a platen at z = 0 at 0.5 m/s.
double platen_rebound(double zeta, int steps_per_contact) {
  const double kw = 1e8, v0 = 0.5;
  Scene s = ball_scene(kR, 1e7, 0.0);
  s.contact.normal_damping = zeta;
  s.walls.push_back(platen_settings("bottom", {0, 0, 0}, {0, 0, 1}, 5e-3, kw));
  auto e = scene_engine(s, BallInput{{{0, 0, kR + 1e-7}}, {kR}, {{0, 0, -v0}}});
  e->set_timestep(contact_time(kw, ball_mass(s), zeta) / steps_per_contact);
  bool touched = false;
  for (int step = 0; step < 100 * steps_per_contact; ++step) {
    e->cycle(1);
    const bool touching = e->contact_counts()[0] > 0;
    touched = touched || touching;
    if (touched && !touching) break;
  }
  EXPECT_TRUE(touched);
  return e->velocities()[0][2] / v0;
}

// Relative separation speed / approach speed of a head-on pair at 0.05 m/s each.
double pair_restitution(double zeta, int steps_per_contact) {
  const double k = 1e7, v0 = 0.05;
  Scene s = ball_scene(kR, k, 0.0);
  s.contact.normal_damping = zeta;
  auto e = scene_engine(
      s, BallInput{{{-kR - 1e-8, 0, 0}, {kR + 1e-8, 0, 0}}, {kR, kR}, {{v0, 0, 0}, {-v0, 0, 0}}});
  e->set_timestep(contact_time(k, 0.5 * ball_mass(s), zeta) / steps_per_contact);
  bool touched = false;
  for (int step = 0; step < 100 * steps_per_contact; ++step) {
    e->cycle(1);
    const bool touching = !e->contacts().empty();
    touched = touched || touching;
    if (touched && !touching) break;
  }
  EXPECT_TRUE(touched);
  const auto v = e->velocities();
  return (v[1][0] - v[0][0]) / (2 * v0);
}

// Issue 33.4: the ball-wall contacts take contact.normal_damping (before: no damping at
// walls, the ball rebounded at 0.49991 m/s).
TEST(DampedImpact, PlatenReboundAtTheDampedOscillatorsRestitution) {
  const double e = platen_rebound(0.5, 50);
  record({"damped_impact", "linear", "platen, zeta 0.5", 0.5, "rebound speed / impact speed", e,
          restitution(0.5), 0.005 * restitution(0.5)});
}

// Issue 33.5: the dashpot's normal velocity at the force's time makes the restitution second
// order in dt (before: 3.2 % low at t_c/50).
TEST(DampedImpact, PairRestitutionWithinHalfAPercentAtFiftyStepsPerContact) {
  for (double zeta : {0.1, 0.3, 0.5}) {
    const double e = pair_restitution(zeta, 50);
    record({"damped_impact", "linear", "pair, t_c/50", zeta, "rebound speed / impact speed", e,
            restitution(zeta), 0.005 * restitution(zeta)});
  }
}

TEST(DampedImpact, RestitutionErrorIsSecondOrderInTheTimestep) {
  const double exact = restitution(0.5);
  const double coarse = std::abs(pair_restitution(0.5, 25) / exact - 1.0);
  const double fine = std::abs(pair_restitution(0.5, 50) / exact - 1.0);
  // Halving dt quarters a second-order error (halves a first-order one).
  EXPECT_LT(fine, coarse / 3.0) << "error " << coarse << " at t_c/25, " << fine << " at t_c/50";
}

}  // namespace
}  // namespace dem
