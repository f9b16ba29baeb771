// Bitumen film geometry factor (SPEC 5.5): the film's aspect ratio follows incompressibility,
// A = A_init (T0/T)^(3/2), equal to the literal incremental product of the SPEC, and the
// tensile Burgers parameters are scaled by T_TF(A)/T_TF(A_init).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <vector>

#include "support/contact_driver.hpp"
#include "support/held_pair.hpp"
#include "support/physics_setup.hpp"

namespace dem {
namespace {

using namespace dem::testing;

constexpr double kKm = 1e7, kCm = 1e5, kKk = 5e6, kCk = 1e4;  // tensile set, tau = 2 ms
constexpr double kEc = 1e6;                                   // modified model compression
constexpr double kT0 = 2e-6, kAInit = 10, kA0 = 3.1;
constexpr double kDt = 2e-5;
const V3 kX{1, 0, 0};

using ModifiedFilmLaw = BurgersLaw<true, true, true>;
using DefaultFilmLaw = BurgersLaw<false, true, true>;

template <class Law>
Law film_law(double creep_exponent = 1) {
  Law law;
  law.normal.compression = burgers_params(1e6, 3e4, 4e6, 5e3);  // default model only
  law.normal.tension = burgers_params(kKm, kCm, kKk, kCk);
  law.normal.ec = kEc;
  law.normal.film.half_thickness = kT0;
  law.normal.film.aspect_ratio = kAInit;
  law.normal.film.a0 = kA0;
  law.normal.film.creep_exponent = creep_exponent;
  law.shear.params = burgers_params(kKm, kCm, kKk, kCk);
  law.mu = 0.5;
  law.bonds.strength.normal_mean = 1e30;
  law.bonds.strength.shear_mean = 1e30;
  return law;
}

// T_TF(A) = (A/A0)^((n+1)/n) + 1, written out.
double stiffening(double a, double n = 1) { return std::pow(a / kA0, (n + 1) / n) + 1; }

// Overlaps (m) through compression and tension, each held for 20 steps: the film opens up
// to T = 2 T0 (A = A_init / 2^1.5, a stiffening factor 0.2 of the initial one).
std::vector<double> overlap_history() {
  const double levels[] = {5e-7,  2e-7,    -3e-7, -8e-7, -1.5e-6, -1.1e-6, -2.2e-6,
                           -3e-6, -2.4e-6, 1e-7,  -1e-6, -3.5e-6, -2.8e-6};
  std::vector<double> u;
  for (double level : levels)
    for (int s = 0; s < 20; ++s) u.push_back(level);
  return u;
}

template <class Law>
void check_aspect_ratio() {
  ContactDriver<Law> d(film_law<Law>(), kDt);
  d.bond();
  const auto u = overlap_history();
  double a_inc = 0, t_inc = 0;  // the SPEC's incremental update, from formation
  double closed_err = 0, inc_err = 0, t_err = 0;
  for (std::size_t s = 0; s < u.size(); ++s) {
    d.force(contact_geometry(kX, u[s]));
    const double a = host_value(d.history().n.film.aspect_ratio);
    const double t = host_value(d.history().n.film.half_thickness);
    if (s == 0) {
      // The film forms at the first update.
      a_inc = kAInit, t_inc = kT0;
    } else {
      const double du = -(u[s] - u[s - 1]);  // change of the normal separation
      a_inc *= std::pow(t_inc / (t_inc + 0.5 * du), 1.5);
      t_inc += 0.5 * du;
    }
    const double t_total = kT0 + 0.5 * (u[0] - u[s]);  // total separation change / 2
    t_err = std::max(t_err, std::abs(t - t_total) / kT0);
    closed_err = std::max(closed_err, std::abs(a / (kAInit * std::pow(kT0 / t_total, 1.5)) - 1));
    inc_err = std::max(inc_err, std::abs(a / a_inc - 1));
  }
  EXPECT_LT(t_err, 1e-12);
  EXPECT_LT(closed_err, 1e-12);
  EXPECT_LT(inc_err, 1e-12);
  // The film at the end: T = T0 + (5e-7 + 2.8e-6)/2.
  EXPECT_NEAR(host_value(d.history().n.film.aspect_ratio),
              kAInit * std::pow(kT0 / (kT0 + 1.65e-6), 1.5), 1e-12);
}

TEST(Film, AspectRatioFollowsIncompressibilityModifiedModel) {
  check_aspect_ratio<ModifiedFilmLaw>();
}
TEST(Film, AspectRatioFollowsIncompressibilityDefaultModel) {
  check_aspect_ratio<DefaultFilmLaw>();
}

// The normal force of the film laws written out: in tension the SPEC 5.4 Burgers element
// with the tensile set scaled by T_TF(A)/T_TF(A_init) of this step's film, relaxed when the
// contact enters tension; in compression Ec U (modified) or the unscaled compression set.
// The film forms at the first step (T = T0 at its overlap), then T = T0 + (total separation
// change)/2 and A = A_init (T0/T)^(3/2) (SPEC 5.5). `unscaled` is the tensile element without
// the factor, to show that it matters.
template <bool kModified>
struct ReferenceFilmNormal {
  ReferenceBurgers tension{kKm, kCm, kKk, kCk}, unscaled = tension;
  ReferenceBurgers compression{1e6, 3e4, 4e6, 5e3};
  double u_first = 0, u_prev = 0;
  bool formed = false;
  double scale = 1;  // the factor of the last step

  // The normal force for the overlap u of the next step.
  double step(double u) {
    if (!formed) u_first = u, formed = true;
    const double t = kT0 + 0.5 * (u_first - u);
    const double a = kAInit * std::pow(kT0 / t, 1.5);
    scale = stiffening(a) / stiffening(kAInit);
    double expected;
    if (u > 0) {
      tension.relax(), unscaled.relax();
      if (u_prev <= 0) compression.relax();
      compression.step(u - std::max(u_prev, 0.0), kDt);
      expected = kModified ? kEc * u : compression.f;
    } else {
      if (u_prev > 0) tension.relax(), unscaled.relax();
      tension.km = kKm * scale, tension.cm = kCm * scale;
      tension.kk = kKk * scale, tension.ck = kCk * scale;
      const double du = u - std::min(u_prev, 0.0);
      tension.step(du, kDt);
      unscaled.step(du, kDt);
      expected = tension.f;
    }
    u_prev = u;
    return expected;
  }
};

// The single contact against the reference.
template <class Law>
void check_tensile_scaling() {
  const Law law = film_law<Law>();
  ContactDriver<Law> d(law, kDt);
  d.bond();
  const auto u = overlap_history();
  ReferenceFilmNormal<std::is_same_v<Law, ModifiedFilmLaw>> ref;
  double err = 0, stiffness_err = 0, unscaled_gap = 0, smallest_scale = 1;
  for (std::size_t s = 0; s < u.size(); ++s) {
    const double fn = d.force(contact_geometry(kX, u[s])).x;
    const double expected = ref.step(u[s]);
    if (u[s] <= 0) {
      smallest_scale = std::min(smallest_scale, ref.scale);
      unscaled_gap =
          std::max(unscaled_gap, std::abs(ref.unscaled.f - ref.tension.f) / (kKm * 1e-6));
      // Instantaneous stiffness (SPEC 4): the scaled tensile Maxwell spring (> Ec here).
      stiffness_err =
          std::max(stiffness_err, std::abs(d.normal_stiffness() / (kKm * ref.scale) - 1));
    }
    err = std::max(err, std::abs(fn - expected) / (kKm * 1e-6));
  }
  EXPECT_LT(err, 1e-9);
  EXPECT_LT(stiffness_err, 1e-12);
  // The scaling matters: the film opened to a factor 0.2, and the unscaled element is far off.
  EXPECT_LT(smallest_scale, 0.25);
  EXPECT_GT(unscaled_gap, 0.5);
  EXPECT_EQ(d.bond_state(), kBonded);
}

TEST(Film, TensileBurgersSetScaledByStiffeningFactorModifiedModel) {
  check_tensile_scaling<ModifiedFilmLaw>();
}
TEST(Film, TensileBurgersSetScaledByStiffeningFactorDefaultModel) {
  check_tensile_scaling<DefaultFilmLaw>();
}

// Through the engine: a bonded film pair (bonded at a small overlap) compressed by 5e-7 m
// in its first step (the film forms there), opened step by step to about T = 1.9 T0,
// held, closed part of the way and held again. The force of each step against the
// reference, with the engine's overlap.
template <class Law>
void check_engine_tensile_scaling() {
  constexpr bool kModified = std::is_same_v<Law, ModifiedFilmLaw>;
  Law law = film_law<Law>();
  // A soft shear spring, so the critical step follows the normal stiffness (SPEC 4):
  // max(compression spring, scaled tensile Maxwell spring) of this step's film.
  const double ks = 1e5, kc = kModified ? kEc : 1e6;
  law.shear.params = burgers_params(ks, kCm, kKk, kCk);
  HeldPair pair(law, kDt, 1e-7);
  ASSERT_EQ(pair.bond(), 1);
  const double m = ball_mass(pair.radius());
  std::vector<double> u;
  const double opened = 5e-7 - 1.2e-8 * 299, closed = opened + 4e-8 * 50;
  for (int s = 0; s < 300; ++s) u.push_back(5e-7 - 1.2e-8 * s);  // to -3.088e-6
  for (int s = 0; s < 100; ++s) u.push_back(opened);
  for (int s = 1; s <= 50; ++s) u.push_back(opened + 4e-8 * s);  // to -1.088e-6
  for (int s = 0; s < 50; ++s) u.push_back(closed);
  ReferenceFilmNormal<kModified> ref;
  double err = 0, stiffness_err = 0, unscaled_gap = 0, smallest_scale = 1;
  int tension_steps = 0, bond = -1;
  for (std::size_t s = 0; s < u.size(); ++s) {
    const ContactRecord c = pair.step(u[s]);
    const double fn = pair.normal_force(c);
    const double expected = ref.step(c.overlap);
    const double tc = pair.engine().critical_timestep(false).t_crit;
    stiffness_err =
        std::max(stiffness_err, std::abs((m / (tc * tc) - ks) / std::max(kc, kKm * ref.scale) - 1));
    if (c.overlap <= 0) {
      smallest_scale = std::min(smallest_scale, ref.scale);
      unscaled_gap =
          std::max(unscaled_gap, std::abs(ref.unscaled.f - ref.tension.f) / (kKm * 1e-6));
      ++tension_steps;
    }
    err = std::max(err, std::abs(fn - expected) / (kKm * 1e-6));
    bond = c.bond;
  }
  EXPECT_EQ(bond, kBonded);
  EXPECT_EQ(tension_steps, 458);
  // Measured 2e-15 each; a factor two in T's change or the exponent 3/2 gives 0.14-0.25.
  EXPECT_LT(err, 1e-9);
  EXPECT_LT(stiffness_err, 1e-9);
  // T reached T0 + (5e-7 + 3.088e-6)/2: A = 3.84, a factor 0.22; unscaled is far off.
  EXPECT_NEAR(smallest_scale,
              stiffening(kAInit * std::pow(kT0 / (kT0 + 1.794e-6), 1.5)) / stiffening(kAInit),
              1e-9);
  EXPECT_LT(smallest_scale, 0.25);
  EXPECT_GT(unscaled_gap, 0.5);
}

TEST(FilmEngine, TensileBurgersSetOfAnOpenedPairScaledByStiffeningFactorModifiedModel) {
  check_engine_tensile_scaling<ModifiedFilmLaw>();
}
TEST(FilmEngine, TensileBurgersSetOfAnOpenedPairScaledByStiffeningFactorDefaultModel) {
  check_engine_tensile_scaling<DefaultFilmLaw>();
}

// A thinning film (grains approaching in tension) stiffens, with the exponent (n+1)/n.
TEST(Film, StiffeningFactorExponentFollowsTheCreepExponent) {
  for (const double n : {1.0, 2.0, 0.5}) {
    ContactDriver<ModifiedFilmLaw> d(film_law<ModifiedFilmLaw>(n), kDt);
    d.bond();
    d.force(contact_geometry(kX, -1e-6));  // forms the film
    d.force(contact_geometry(kX, -4e-7));  // thinner by 3e-7 m
    const double a = kAInit * std::pow(kT0 / (kT0 - 3e-7), 1.5);
    EXPECT_NEAR(d.normal_stiffness() / (kKm * stiffening(a, n) / stiffening(kAInit, n)), 1.0, 1e-12)
        << "n = " << n;
  }
}

// A film squeezed to T <= 0 (overlap 2 T0 beyond formation) has no aspect ratio; the contact
// is in compression then, and its instantaneous stiffness (and the critical step) must stay
// finite for any creep exponent.
TEST(Film, SqueezedFilmKeepsAFiniteStiffness) {
  for (const double n : {1.0, 2.0}) {
    ContactDriver<ModifiedFilmLaw> d(film_law<ModifiedFilmLaw>(n), kDt);
    d.bond();
    d.force(contact_geometry(kX, 1e-7));
    const V3 f = d.force(contact_geometry(kX, 1e-7 + 2.5 * kT0));
    EXPECT_NEAR(f.x / (kEc * (1e-7 + 2.5 * kT0)), 1.0, 1e-12);
    const double k = d.normal_stiffness();
    EXPECT_TRUE(std::isfinite(k)) << "n = " << n;
    EXPECT_GE(k, kEc);
    // Re-opened into tension: the film is recomputed from T > 0.
    const V3 g = d.force(contact_geometry(kX, -1e-7));
    EXPECT_TRUE(std::isfinite(g.x));
    const double t = kT0 + 0.5 * (1e-7 + 1e-7);
    EXPECT_NEAR(host_value(d.history().n.film.aspect_ratio) / (kAInit * std::pow(kT0 / t, 1.5)),
                1.0, 1e-12);
  }
}

// Through the engine: a bonded pair pulled apart steadily; the critical step follows the
// film-scaled tensile Maxwell spring.
TEST(Film, CriticalStepFollowsTheScaledTensileSpring) {
  const double r = 1e-3, m = ball_mass(r), inertia = 0.4 * m * r * r;
  EngineSettings s = plain_settings(0, 0, 0);
  ModifiedFilmLaw law = film_law<ModifiedFilmLaw>();
  law.shear.params = burgers_params(1e5, kCm, kKk, kCk);  // translation limits
  s.ball_law = law;
  const double u0 = 1e-7;
  Engine e(s, BallInput{{{0, 0, 0}, {2 * r - u0, 0, 0}}, {r, r}}, {});
  ASSERT_EQ(e.bond_contacts(), 1);
  e.set_timestep(1e-7);
  double gap = -u0;
  for (int step = 0; step < 30; ++step) {
    gap += 1e-7;
    e.set_positions({{0, 0, 0}, {2 * r + gap, 0, 0}});
    e.set_velocities({{0, 0, 0}, {0, 0, 0}});
    e.cycle(1);
  }
  ASSERT_EQ(e.contacts().size(), 1u);
  // The film formed at the first cycle, at U = 0 (gap 0): T = T0 + gap/2.
  const double t = kT0 + 0.5 * gap;
  const double kt = kKm * stiffening(kAInit * std::pow(kT0 / t, 1.5)) / stiffening(kAInit);
  ASSERT_GT(kt, kEc);
  const double expected = std::min(std::sqrt(m / (kt + 1e5)), std::sqrt(inertia / (1e5 * r * r)));
  EXPECT_NEAR(e.critical_timestep(false).t_crit / expected, 1.0, 1e-9);
}

}  // namespace
}  // namespace dem
