// Hertz-Mindlin closed forms (docs/contact-hertz-mindlin.md): for a head-on elastic impact
// at relative speed v of bodies with reduced mass m*, reduced radius R* and modulus E*
//   max overlap    d_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5)
//   duration       t_c   = 2.9432 d_max / v = 2.8683 (m*^2 / (R* E*^2 v))^(1/5)
// (Johnson 1985, Sec. 11.4; the 2.87 of Chung & Ooi 2011), restitution 1; the Rayleigh
// timestep pi R sqrt(rho/G) / (0.1631 nu + 0.8766).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "protocol/hertz_restitution.hpp"
#include "support/physics_setup.hpp"

namespace dem {
namespace {

using namespace dem::testing;

// Glass spheres of Chung & Ooi (2011), test 1.
constexpr double kE = 48e9, kNu = 0.20, kRho = 2800, kR = 0.010;

double mass(double r) { return kRho * 4.0 / 3.0 * std::numbers::pi * r * r * r; }

HertzMindlinLaw glass_law(double e_star, double restitution = 1.0) {
  HertzMindlinLaw law;
  law.e_star = e_star;
  law.g_star = kE / (4 * (2 - kNu) * (1 + kNu));  // G* of two equal bodies
  law.mu = 0.35;
  law.beta = restitution_beta(restitution);
  law.shear_modulus = kE / (2 * (1 + kNu));
  law.poisson = kNu;
  return law;
}

EngineSettings hertz_settings(const HertzMindlinLaw& law) {
  EngineSettings s;
  s.density = kRho;
  s.ball_law = law;
  s.skin = 1e-4;
  s.local_damping = 0.0;
  return s;
}

struct Impact {
  double duration = 0, max_overlap = 0, rebound_speed = 0;
};

// Steps `e` until the contact of ball 0 with ball 1 (or, with one ball, with the wall) has
// ended; overlap from positions, duration from the steps with a contact.
Impact run_impact(Engine& e, bool wall) {
  Impact out;
  int in_contact = 0;
  bool touched = false;
  for (int s = 0; s < 200000; ++s) {
    e.cycle(1);
    const auto x = e.positions();
    const double overlap = wall ? kR - x[0][2] : 2 * kR - std::abs(x[1][0] - x[0][0]);
    const bool touching = overlap > 0;
    if (touching)
      ++in_contact, touched = true, out.max_overlap = std::max(out.max_overlap, overlap);
    if (touched && !touching) break;
  }
  out.duration = in_contact * e.timestep();
  const auto v = e.velocities();
  out.rebound_speed = wall ? v[0][2] : v[1][0] - v[0][0];
  return out;
}

TEST(HertzMindlin, HeadOnSphereSphereImpactMatchesHertzTheory) {
  const double v = 10.0;  // each sphere, so the relative speed is 2 v
  const double e_star = kE / (2 * (1 - kNu * kNu)), r_star = kR / 2, m_star = mass(kR) / 2;
  const double vr = 2 * v;
  const double d_max = std::pow(15 * m_star * vr * vr / (16 * e_star * std::sqrt(r_star)), 0.4);
  const double t_c = 2.8683 * std::pow(m_star * m_star / (r_star * e_star * e_star * vr), 0.2);
  Engine e(hertz_settings(glass_law(e_star)),
           BallInput{{{-kR - 1e-6, 0, 0}, {kR + 1e-6, 0, 0}}, {kR, kR}, {{v, 0, 0}, {-v, 0, 0}}},
           {});
  e.set_timestep(t_c / 2000);
  const Impact i = run_impact(e, false);
  EXPECT_NEAR(i.max_overlap / d_max, 1.0, 0.01);
  EXPECT_NEAR(i.duration / t_c, 1.0, 0.01);
  EXPECT_NEAR(i.rebound_speed / vr, 1.0, 0.001);  // elastic: restitution 1
}

// Chung & Ooi (2011) test 2: an aluminium-alloy sphere on a platen of the same alloy.
TEST(HertzMindlin, SphereWallImpactMatchesHertzTheory) {
  const double e_al = 70e9, nu_al = 0.33, rho_al = 2699, v = 0.2;
  const double e_star = 1.0 / (2 * (1 - nu_al * nu_al) / e_al);
  const double m = rho_al * 4.0 / 3.0 * std::numbers::pi * kR * kR * kR;
  const double d_max = std::pow(15 * m * v * v / (16 * e_star * std::sqrt(kR)), 0.4);
  const double t_c = 2.8683 * std::pow(m * m / (kR * e_star * e_star * v), 0.2);
  HertzMindlinLaw law = glass_law(e_star);
  EngineSettings s = hertz_settings(law);
  s.density = rho_al;
  WallState floor = platen("bottom", {0, 0, 0}, {0, 0, 1}, 1.0, 0.0);
  floor.law.hertz = law;
  Engine e(s, BallInput{{{0, 0, kR + 1e-7}}, {kR}, {{0, 0, -v}}}, {floor});
  e.set_timestep(t_c / 2000);
  const Impact i = run_impact(e, true);
  EXPECT_NEAR(i.max_overlap / d_max, 1.0, 0.01);
  EXPECT_NEAR(i.duration / t_c, 1.0, 0.01);
  EXPECT_NEAR(i.rebound_speed / v, 1.0, 0.001);
}

// Damping proportional to sqrt(Sn m*) ~ U^(1/4) gives a restitution that does not depend on
// the impact speed (Tsuji et al. 1992), and with the 2 sqrt(5/6) factor it is e to 1 %.
TEST(HertzMindlin, RestitutionDampingIsIndependentOfImpactSpeed) {
  const double e_star = kE / (2 * (1 - kNu * kNu)), r_star = kR / 2, m_star = mass(kR) / 2;
  double cor[2];
  const double speeds[2] = {0.5, 10.0};
  for (int k = 0; k < 2; ++k) {
    const double v = speeds[k], vr = 2 * v;
    const double t_c = 2.8683 * std::pow(m_star * m_star / (r_star * e_star * e_star * vr), 0.2);
    Engine e(hertz_settings(glass_law(e_star, 0.5)),
             BallInput{{{-kR - 1e-7, 0, 0}, {kR + 1e-7, 0, 0}}, {kR, kR}, {{v, 0, 0}, {-v, 0, 0}}},
             {});
    e.set_timestep(t_c / 2000);
    cor[k] = run_impact(e, false).rebound_speed / vr;
  }
  std::printf("restitution for e = 0.5: %.5f at 1 m/s, %.5f at 20 m/s\n", cor[0], cor[1]);
  EXPECT_NEAR(cor[0] / cor[1], 1.0, 1e-3) << cor[0] << " vs " << cor[1];
  EXPECT_NEAR(cor[1], 0.5, 0.005) << cor[1];  // measured 0.49996
}

TEST(HertzMindlin, CriticalTimestepIsTheRayleighTime) {
  const double e_star = kE / (2 * (1 - kNu * kNu));
  Engine e(hertz_settings(glass_law(e_star)), BallInput{{{0, 0, 0}, {0.05, 0, 0}}, {kR, 0.5 * kR}},
           {});
  const double g = kE / (2 * (1 + kNu));
  const double expected =
      std::numbers::pi * 0.5 * kR * std::sqrt(kRho / g) / (0.1631 * kNu + 0.8766);
  const CriticalStep c = e.critical_timestep(false);
  EXPECT_NEAR(c.t_crit / expected, 1.0, 1e-9);
  EXPECT_EQ(c.ball, 1);  // the smaller ball limits
}

}  // namespace
}  // namespace dem
