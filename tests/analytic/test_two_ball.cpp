// Two-ball closed forms (SPEC 5.1, 4): head-on collision duration pi sqrt(m_eff/k) and
// restitution 1 without damping; critical timestep sqrt(m/k).
#include <gtest/gtest.h>

#include "support/physics_setup.hpp"

namespace dem {
namespace {

using namespace dem::testing;

TEST(TwoBall, HeadOnCollisionDurationAndRestitution) {
  const double r = 1e-3, k = 1e6, v0 = 0.05;
  Engine e(plain_settings(k, 0.5 * k, 0.5),
           BallInput{{{-r - 1e-7, 0, 0}, {r + 1e-7, 0, 0}}, {r, r}, {{v0, 0, 0}, {-v0, 0, 0}}}, {});
  const double m_eff = 0.5 * ball_mass(r);
  const double t_contact = std::numbers::pi * std::sqrt(m_eff / k);
  e.set_timestep(t_contact / 2000.0);
  int in_contact = 0;
  bool touched = false, released = false;
  for (int s = 0; s < 20000 && !released; ++s) {
    e.cycle(1);
    const bool touching = !e.contacts().empty();
    if (touching) ++in_contact, touched = true;
    if (touched && !touching) released = true;
  }
  ASSERT_TRUE(released);
  const double duration = in_contact * e.timestep();
  EXPECT_NEAR(duration / t_contact, 1.0, 0.01);
  const auto v = e.velocities();
  const double restitution = (v[1][0] - v[0][0]) / (2 * v0);
  EXPECT_NEAR(restitution, 1.0, 0.01);
  EXPECT_NEAR(v[0][1], 0.0, 1e-12);  // head on: no shear force, no spin
}

TEST(TwoBall, CriticalTimestepIsSqrtMassOverStiffness) {
  const double r = 1e-3, k = 2e6;
  // Shear stiffness zero: only the translational estimate sqrt(m / kn) applies.
  Engine e(plain_settings(k, 0.0, 0.5), BallInput{{{0, 0, 0}, {2 * r - 1e-6, 0, 0}}, {r, r}}, {});
  EXPECT_NEAR(e.critical_timestep(false).t_crit / std::sqrt(ball_mass(r) / k), 1.0, 1e-9);
  // With shear stiffness the rotational estimate sqrt(I / (ks l^2)) limits: I = 2/5 m r^2.
  const double ks = k;
  Engine f(plain_settings(k, ks, 0.5), BallInput{{{0, 0, 0}, {2 * r - 1e-6, 0, 0}}, {r, r}}, {});
  const double l = r - 0.5e-6;
  const double t_rot = std::sqrt(0.4 * ball_mass(r) * r * r / (ks * l * l));
  const double t_tran = std::sqrt(ball_mass(r) / (k + ks));
  EXPECT_NEAR(f.critical_timestep(false).t_crit / std::min(t_rot, t_tran), 1.0, 1e-9);
}

TEST(TwoBall, CriticalTimestepOfAChainOfContacts) {
  // The middle ball of three touching in a row feels two springs: t = sqrt(m / 2k).
  const double r = 1e-3, k = 1e6;
  Engine e(plain_settings(k, 0.0, 0.0),
           BallInput{{{-2 * r + 1e-6, 0, 0}, {0, 0, 0}, {2 * r - 1e-6, 0, 0}}, {r, r, r}}, {});
  const CriticalStep c = e.critical_timestep(false);
  EXPECT_NEAR(c.t_crit / std::sqrt(ball_mass(r) / (2 * k)), 1.0, 1e-9);
  EXPECT_EQ(c.ball, 1);
}

// The unbalanced force in newtons (issue 32 item 4): a chain of three balls overlapping by
// U and 2U at rest: the outer balls carry k U and 2 k U, the middle one k U; mean 4/3 k U, max
// 2 k U (linear law, contact stiffness k).
TEST(TwoBall, UnbalancedForceInNewtonsMeanAndMax) {
  const double r = 1e-3, k = 1e6, u = 1e-7;
  Engine e(plain_settings(k, 0.0, 0.0),
           BallInput{{{-2 * r + u, 0, 0}, {0, 0, 0}, {2 * r - 2 * u, 0, 0}}, {r, r, r}}, {});
  e.set_timestep(1e-9);
  e.cycle(1);
  const Measurements m = e.measure();
  EXPECT_NEAR(m.max_unbalanced / (2 * k * u), 1.0, 1e-6);
  EXPECT_NEAR(m.mean_unbalanced / (4.0 / 3.0 * k * u), 1.0, 1e-6);
}

TEST(TwoBall, DensityScalingGrowsTheStepWithItsSquareRoot) {
  const double r = 1e-3, k = 2e6;
  EngineSettings s = plain_settings(k, 0.0, 0.5);
  Engine a(s, BallInput{{{0, 0, 0}, {2 * r - 1e-6, 0, 0}}, {r, r}}, {});
  s.density *= 1e4;
  Engine b(s, BallInput{{{0, 0, 0}, {2 * r - 1e-6, 0, 0}}, {r, r}}, {});
  EXPECT_NEAR(b.critical_timestep(false).t_crit / a.critical_timestep(false).t_crit, 100.0, 1e-9);
}

}  // namespace
}  // namespace dem
