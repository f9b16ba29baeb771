// Contact bonds (SPEC 5.3): tensile failure at phi_n (both forces zeroed), shear failure at
// phi_s (forces of that step kept, Coulomb slip after), removed bonds staying frictional
// after the pair leaves the neighbour list and touches again, breaks recorded by the
// engine, and seeded random strengths.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "support/contact_driver.hpp"
#include "support/physics_setup.hpp"

namespace dem {
namespace {

using namespace dem::testing;

using ModifiedBondedLaw = BurgersLaw<true, false, true>;
const V3 kX{1, 0, 0};
constexpr double kDt = 1e-6;
constexpr double kKm = 1e7, kCm = 1e5, kKk = 5e6, kCk = 1e4;

BondedLinearLaw linear_bonded(double phi_n, double phi_s, double mu) {
  BondedLinearLaw law;
  law.normal.kc = 2e7;
  law.normal.kt = 5e6;
  law.shear.ks = 1e7;
  law.mu = static_cast<Real>(mu);
  law.bonds.strength.normal_mean = static_cast<Real>(phi_n);
  law.bonds.strength.shear_mean = static_cast<Real>(phi_s);
  return law;
}

ModifiedBondedLaw burgers_bonded(double phi_n, double phi_s, double mu) {
  ModifiedBondedLaw law;
  law.normal.ec = 2e7;
  law.normal.tension = burgers_params(kKm, kCm, kKk, kCk);
  law.shear.params = burgers_params(kKm, kCm, kKk, kCk);
  law.mu = static_cast<Real>(mu);
  law.bonds.strength.normal_mean = static_cast<Real>(phi_n);
  law.bonds.strength.shear_mean = static_cast<Real>(phi_s);
  return law;
}

// Tensile force of a relaxed contact pulled to the separation -U in one step: Kt U for the
// split-linear law, U/C of SPEC 5.4 for the Burgers tensile element.
double tension_compliance(const BondedLinearLaw& law) { return 1 / law.normal.kt; }
double tension_compliance(const ModifiedBondedLaw&) {
  const double a = 1 + kKk * kDt / (2 * kCk);
  return kDt / (2 * kCk * a) + 1 / kKm + kDt / (2 * kCm);
}

template <class Law>
void check_tensile_failure(const Law& law) {
  const double phi_n = 2.0;
  for (const double margin : {-1e-6, 1e-6}) {
    ContactDriver<Law> d(law, kDt);
    d.bond();
    // A first step at U = 0 with sliding, so the shear force is not zero.
    const V3 slide{0, 1e-2, 0};
    const V3 f0 = d.force(contact_geometry(kX, 0.0, slide));
    ASSERT_GT(std::abs(f0.y), 0);
    const double u = -phi_n * tension_compliance(law) * (1 + margin);
    const V3 f = d.force(contact_geometry(kX, u, slide));
    if (margin < 0) {
      EXPECT_EQ(d.bond_state(), kBonded);
      EXPECT_EQ(d.break_count(), 0);
      EXPECT_NEAR(f.x / -phi_n, 1 + margin, 1e-9);  // the tension is carried
      EXPECT_GT(std::abs(f.y), 0);
      EXPECT_TRUE(d.engaged(u));
    } else {
      EXPECT_EQ(d.bond_state(), kBroken);
      ASSERT_EQ(d.break_count(), 1);
      const BreakEvent e = d.last_break();
      EXPECT_EQ(e.mode, kTensileBreak);
      EXPECT_EQ(e.gi, 0);
      EXPECT_EQ(e.gj, 1);
      EXPECT_EQ(f.x, 0);  // both forces zeroed ...
      EXPECT_EQ(f.y, 0);
      EXPECT_EQ(f.z, 0);
      EXPECT_EQ(norm(d.stored_shear()), 0);  // ... and the state reset
      EXPECT_FALSE(d.engaged(u));            // a broken pair does not pull
    }
  }
}

TEST(Bonds, TensionJustBelowStrengthHoldsJustAboveBreaksLinear) {
  check_tensile_failure(linear_bonded(2.0, 1e30, 0.5));
}
TEST(Bonds, TensionJustBelowStrengthHoldsJustAboveBreaksBurgers) {
  check_tensile_failure(burgers_bonded(2.0, 1e30, 0.5));
}

// Expected elastic shear force of each step for a contact sliding at vs along y.
std::vector<double> shear_history(const BondedLinearLaw& law, double vs, int steps) {
  std::vector<double> f(steps);
  for (int s = 0; s < steps; ++s) f[s] = -law.shear.ks * vs * kDt * (s + 1);
  return f;
}
std::vector<double> shear_history(const ModifiedBondedLaw&, double vs, int steps) {
  ReferenceBurgers ref{kKm, kCm, kKk, kCk};
  std::vector<double> f(steps);
  for (int s = 0; s < steps; ++s) ref.step(-vs * kDt, kDt), f[s] = ref.f;
  return f;
}

// Compressed contact (Fn = 20 N) sliding along y; bond shear strength between the shear
// forces of steps 49 and 50, slip limit mu Fn = 2 N far below it.
template <class Law>
void check_shear_failure(Law law) {
  const double u = 1e-6, fn = 2e7 * u, mu = 0.1, vs = 1e-2;
  const int k_break = 50;
  const auto expected = shear_history(law, vs, k_break + 5);
  law.mu = static_cast<Real>(mu);
  law.bonds.strength.shear_mean =
      static_cast<Real>(0.5 * (std::abs(expected[k_break - 2]) + std::abs(expected[k_break - 1])));
  ASSERT_GT(std::abs(expected[k_break - 2]), mu * fn);  // the bond holds beyond the slip limit
  ContactDriver<Law> d(law, kDt);
  d.bond();
  for (int s = 0; s < k_break + 5; ++s) {
    const V3 f = d.force(contact_geometry(kX, u, V3{0, vs, 0}));
    EXPECT_NEAR(f.x / fn, 1.0, 1e-12) << "step " << s;
    if (s < k_break - 1) {
      EXPECT_EQ(d.bond_state(), kBonded) << "step " << s;
      EXPECT_NEAR(f.y / expected[s], 1.0, 1e-9) << "step " << s;  // no slip while bonded
    } else if (s == k_break - 1) {
      EXPECT_EQ(d.bond_state(), kBroken);
      ASSERT_EQ(d.break_count(), 1);
      EXPECT_EQ(d.last_break().mode, kShearBreak);
      EXPECT_NEAR(f.y / expected[s], 1.0, 1e-9);  // this step's forces are kept
    } else {
      EXPECT_NEAR(f.y / (-mu * fn), 1.0, 1e-9) << "step " << s;  // Coulomb slip
      EXPECT_NEAR(d.stored_shear().y / (-mu * fn), 1.0, 1e-9);
      EXPECT_EQ(d.break_count(), 1);
    }
    EXPECT_NEAR(f.z, 0.0, 1e-15);
  }
}

TEST(Bonds, ShearFailureKeepsThatStepsForcesThenSlipsLinear) {
  check_shear_failure(linear_bonded(1e30, 1, 0.1));
}
TEST(Bonds, ShearFailureKeepsThatStepsForcesThenSlipsBurgers) {
  check_shear_failure(burgers_bonded(1e30, 1, 0.1));
}

// Two balls along x, ball 1 prescribed (position and velocity) every step.
void drive(Engine& e, double gap, Vec3 v1 = {0, 0, 0}, int steps = 1) {
  const double r = 1e-3;
  for (int s = 0; s < steps; ++s) {
    e.set_positions({{0, 0, 0}, {2 * r + gap, 0, 0}});
    e.set_velocities({{0, 0, 0}, v1});
    e.set_angular_velocities({{0, 0, 0}, {0, 0, 0}});
    e.cycle(1);
  }
}

template <class Law>
void check_removed_bond(Law law, double kn) {
  const double r = 1e-3, u = 1e-6, mu = 0.5, mu_removed = 0.1;
  law.mu = static_cast<Real>(mu);
  law.bonds.removed_friction = static_cast<Real>(mu_removed);
  EngineSettings s = plain_settings(0, 0, 0, 1e-4);
  s.ball_law = law;
  Engine e(s, BallInput{{{0, 0, 0}, {2 * r - u, 0, 0}}, {r, r}}, {});
  e.set_timestep(kDt);
  ASSERT_EQ(e.bond_contacts(), 1);
  EXPECT_EQ(e.measure().bonds, 1);
  ASSERT_EQ(e.remove_bonds(1.0, 7), 1);
  // measure() and contacts() report the last computed step: compute one at rest.
  drive(e, -u);
  {
    const Measurements m = e.measure();
    EXPECT_EQ(m.bonds, 0);
    EXPECT_EQ(m.removed_bonds, 1);
    const auto c = e.contacts();
    ASSERT_EQ(c.size(), 1u);
    EXPECT_EQ(c[0].bond, kRemoved);
  }
  // Slightly apart: no tension.
  drive(e, 1e-7);
  EXPECT_TRUE(e.contacts().empty());
  EXPECT_EQ(e.velocities()[1][0], 0.0);  // no force acted on the ball
  // Far beyond the neighbour cut-off (2 r + skin), then back into contact.
  drive(e, 1e-3);
  EXPECT_EQ(e.pair_count(), 0);
  drive(e, -u);
  {
    const auto c = e.contacts();
    ASSERT_EQ(c.size(), 1u);
    EXPECT_EQ(c[0].bond, kRemoved);
    EXPECT_NEAR(c[0].force[0] / (kn * u), 1.0, 1e-9);
  }
  EXPECT_EQ(e.bond_contacts(), 0);  // never bonds again
  EXPECT_EQ(e.measure().removed_bonds, 1);
  // Sliding: the removed-bond friction applies (not mu, and no bond holding it).
  drive(e, -u, {0, 2e-2, 0}, 100);
  {
    const auto c = e.contacts();
    ASSERT_EQ(c.size(), 1u);
    EXPECT_NEAR(norm3(c[0].shear) / (mu_removed * c[0].force[0]), 1.0, 1e-9);
  }
  // Pulled apart again while in the list: still no tension.
  drive(e, 1e-7);
  EXPECT_TRUE(e.contacts().empty());
  EXPECT_EQ(e.velocities()[1][0], 0.0);
  EXPECT_TRUE(e.breaks().empty());
}

TEST(BondsEngine, RemovedBondStaysFrictionalAfterLeavingTheNeighbourListLinear) {
  BondedLinearLaw law = linear_bonded(1e30, 1e30, 0.5);
  law.normal.kc = 1e6;
  law.shear.ks = 1e6;
  check_removed_bond(law, 1e6);
}
TEST(BondsEngine, RemovedBondStaysFrictionalAfterLeavingTheNeighbourListBurgers) {
  ModifiedBondedLaw law = burgers_bonded(1e30, 1e30, 0.5);
  law.normal.ec = 1e6;
  check_removed_bond(law, 1e6);
}

// bonds.unbonded_shear = "frictional" (SPEC 11): a Burgers contact without an intact bond
// takes a linear shear spring ks capped at mu Fn, so a steady slide below the cap loads it
// elastically, Fs = ks vs t (the Burgers element would creep: less force, growing slower);
// a bonded contact of the same law keeps the Burgers element.
TEST(Bonds, UnbondedBurgersContactWithFrictionalShearIsALinearSpringCappedByFriction) {
  const double ks = 2e5, u = 1e-6, vs = 1e-3, mu = 0.5;
  ModifiedBondedLaw law = burgers_bonded(1e30, 1e30, mu);
  law.normal.ec = 2e7;
  law.shear.params = burgers_params(1e6, 1e-2, 1e6, 1e-2);  // fast creep: a spring would not
  ModifiedBondedLaw frictional = law;
  frictional.shear.frictional_ks = static_cast<Real>(ks);
  const V3 slide{0, vs, 0};
  const int steps = 20;
  ContactDriver<ModifiedBondedLaw> spring(frictional, kDt), burgers(law, kDt);
  V3 fs_spring{0, 0, 0}, fs_burgers{0, 0, 0};
  for (int i = 0; i < steps; ++i) {
    fs_spring = spring.force(contact_geometry(kX, u, slide));
    fs_burgers = burgers.force(contact_geometry(kX, u, slide));
  }
  // Below the cap (mu Ec U = 10 N): the spring's force is ks vs t on the second ball, opposing.
  EXPECT_NEAR(fs_spring.y / (-ks * vs * kDt * steps), 1.0, 1e-9);
  EXPECT_GT(std::abs(fs_spring.y), 2 * std::abs(fs_burgers.y));  // the Burgers element creeps
  // Sliding on: capped at mu Fn, Fn = Ec U.
  for (int i = 0; i < 200000 && std::abs(fs_spring.y) < mu * 2e7 * u * 0.999; ++i)
    fs_spring = spring.force(contact_geometry(kX, u, {0, 1.0, 0}));
  EXPECT_NEAR(std::abs(fs_spring.y) / (mu * 2e7 * u), 1.0, 1e-9);
  EXPECT_NEAR(fs_spring.x / (2e7 * u), 1.0, 1e-9);
  // A bonded contact of the frictional law still shears through the Burgers element.
  ContactDriver<ModifiedBondedLaw> bonded_frictional(frictional, kDt), bonded(law, kDt);
  bonded_frictional.bond();
  bonded.bond();
  V3 a{0, 0, 0}, b{0, 0, 0};
  for (int i = 0; i < steps; ++i) {
    a = bonded_frictional.force(contact_geometry(kX, u, slide));
    b = bonded.force(contact_geometry(kX, u, slide));
  }
  EXPECT_EQ(a.y, b.y);
}

// A bonded pair pulled apart at a constant rate breaks when Kt times the gap reaches phi_n;
// the engine records the break and the pair stays broken (frictional, mu) when it touches
// again.
TEST(BondsEngine, TensileBreakIsRecordedAndTheBrokenPairIsFrictional) {
  const double r = 1e-3, u = 1e-6, phi_n = 0.5, kt = 5e6;
  BondedLinearLaw law = linear_bonded(phi_n, 1e30, 0.3);
  EngineSettings s = plain_settings(0, 0, 0, 1e-4);
  s.ball_law = law;
  Engine e(s, BallInput{{{0, 0, 0}, {2 * r - u, 0, 0}}, {r, r}}, {});
  e.set_timestep(kDt);
  ASSERT_EQ(e.bond_contacts(), 1);
  // Gap grows by 1e-9 m per step: breaks at the first gap >= phi_n/Kt = 1e-7 m.
  int step = 0;
  double gap = 0, break_gap = -1, break_time = -1;
  while (e.breaks().empty() && step < 200) {
    gap = 1e-9 * ++step;
    const double t = e.time();
    drive(e, gap);
    if (!e.breaks().empty()) break_gap = gap, break_time = t;
  }
  ASSERT_EQ(e.breaks().size(), 1u);
  EXPECT_NEAR(break_gap, phi_n / kt, 1.01e-9);
  const BreakEvent b = e.breaks()[0];
  EXPECT_EQ(b.mode, kTensileBreak);
  EXPECT_EQ(b.gi, 0);
  EXPECT_EQ(b.gj, 1);
  EXPECT_DOUBLE_EQ(b.time, break_time);
  EXPECT_NEAR(b.x, r, 1e-6);  // contact point between the balls
  const Measurements m = e.measure();
  EXPECT_EQ(m.broken_bonds, 1);
  EXPECT_EQ(m.bonds, 0);
  EXPECT_TRUE(e.contacts().empty());
  drive(e, -u, {0, 2e-2, 0}, 100);
  const auto c = e.contacts();
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].bond, kBroken);
  EXPECT_NEAR(norm3(c[0].shear) / (0.3 * c[0].force[0]), 1.0, 1e-9);
  EXPECT_EQ(e.bond_contacts(), 0);
}

// Steps of 1e-9 m of opening from touching until a break; -1 if none in `limit` steps. Both
// balls are first carried 0.2 mm along y (more than half the skin): the next step rebuilds
// the neighbour list with the bond in it.
int steps_to_tensile_break(Engine& e, int limit) {
  const double r = 1e-3, shift = 2e-4;
  for (int step = 1; step <= limit; ++step) {
    e.set_positions({{0, shift, 0}, {2 * r + 1e-9 * step, shift, 0}});
    e.set_velocities({{0, 0, 0}, {0, 0, 0}});
    e.set_angular_velocities({{0, 0, 0}, {0, 0, 0}});
    e.cycle(1);
    if (!e.breaks().empty()) return step;
  }
  return -1;
}

// Fixed strengths are the law's and not stored per pair (16 bytes less each); a bond keeps
// the strength it was made with when the engine changes to a law with other fixed strengths,
// also across a neighbour rebuild.
TEST(BondsEngine, FixedStrengthsAreNotStoredAndBondsKeepTheirsWhenTheLawChanges) {
  const double r = 1e-3, u = 1e-6, phi_n = 0.5, kt = 5e6;
  auto engine = [&](const BondedLinearLaw& law) {
    EngineSettings s = plain_settings(0, 0, 0, 1e-4);
    s.ball_law = law;
    auto e = std::make_unique<Engine>(s, BallInput{{{0, 0, 0}, {2 * r - u, 0, 0}}, {r, r}},
                                      std::vector<WallState>{});
    e->set_timestep(kDt);
    return e;
  };
  BondedLinearLaw drawn = linear_bonded(phi_n, 1e30, 0.3);
  drawn.bonds.strength.normal_sd = 1e-3;
  const auto fixed_engine = engine(linear_bonded(phi_n, 1e30, 0.3));
  const auto drawn_engine = engine(drawn);
  ASSERT_EQ(fixed_engine->bond_contacts(), 1);
  ASSERT_EQ(drawn_engine->bond_contacts(), 1);
  ASSERT_EQ(fixed_engine->pair_count(), 1);
  EXPECT_EQ(drawn_engine->contact_bytes() - fixed_engine->contact_bytes(), 2 * sizeof(Real));

  // Bonded under phi_n = 0.5 N, then handed to a law whose bonds never break.
  fixed_engine->set_ball_law(linear_bonded(1e30, 1e30, 0.3));
  EXPECT_EQ(fixed_engine->contact_bytes(), drawn_engine->contact_bytes());
  EXPECT_NEAR(steps_to_tensile_break(*fixed_engine, 200), phi_n / kt / 1e-9, 1.01);
  // The same two laws, the bond made under the second: it holds.
  const auto strong = engine(linear_bonded(1e30, 1e30, 0.3));
  ASSERT_EQ(strong->bond_contacts(), 1);
  strong->set_ball_law(linear_bonded(phi_n, 1e30, 0.3));
  EXPECT_EQ(steps_to_tensile_break(*strong, 200), -1);
}

// Strengths drawn for n pairs (gi, gj) on the device; returns {phi_n, phi_s} on the host.
std::pair<std::vector<double>, std::vector<double>> draw_strengths(const BondStrength& s, int n,
                                                                   bool swap) {
  BondHistory h{IntView("state", n), RealView("phi_n", n), RealView("phi_s", n)};
  Kokkos::parallel_for(
      "draw", Kokkos::RangePolicy<>(0, n), KOKKOS_LAMBDA(const int k) {
        const int gi = k / 7, gj = 100000 + 13 * k;  // many distinct unordered pairs
        if (swap)
          make_bond(s, h, k, gj, gi);
        else
          make_bond(s, h, k, gi, gj);
      });
  auto pn = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), h.phi_n);
  auto ps = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), h.phi_s);
  auto st = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), h.state);
  std::pair<std::vector<double>, std::vector<double>> out;
  for (int k = 0; k < n; ++k) {
    EXPECT_EQ(st(k), kBonded);
    out.first.push_back(pn(k));
    out.second.push_back(ps(k));
  }
  return out;
}

struct Moments {
  double mean, sd;
};
Moments moments(const std::vector<double>& v) {
  double m = 0, q = 0;
  for (double x : v) m += x;
  m /= v.size();
  for (double x : v) q += (x - m) * (x - m);
  return {m, std::sqrt(q / (v.size() - 1))};
}

TEST(Bonds, RandomStrengthsAreSeededAndMatchTheRequestedDistribution) {
  const int n = 40000;
  BondStrength s;
  s.normal_mean = 10, s.normal_sd = 2, s.shear_mean = 5, s.shear_sd = 0.5, s.seed = 42;
  const auto a = draw_strengths(s, n, false);
  const auto b = draw_strengths(s, n, false);
  const auto swapped = draw_strengths(s, n, true);
  EXPECT_EQ(a.first, b.first);  // reproducible
  EXPECT_EQ(a.second, b.second);
  EXPECT_EQ(a.first, swapped.first);  // a property of the unordered pair
  EXPECT_EQ(a.second, swapped.second);
  // Sampling error: mean sd/sqrt(n), sd about sd/sqrt(2n); 4 standard errors.
  const Moments mn = moments(a.first), ms = moments(a.second);
  EXPECT_NEAR(mn.mean, 10, 4 * 2 / std::sqrt(n));
  EXPECT_NEAR(mn.sd, 2, 4 * 2 / std::sqrt(2.0 * n));
  EXPECT_NEAR(ms.mean, 5, 4 * 0.5 / std::sqrt(n));
  EXPECT_NEAR(ms.sd, 0.5, 4 * 0.5 / std::sqrt(2.0 * n));
  // Normal: about 68.3 % within one sd (binomial standard error 0.23 %).
  int within = 0;
  for (double x : a.first) within += std::abs(x - 10) < 2;
  EXPECT_NEAR(within / double(n), 0.6827, 4 * std::sqrt(0.6827 * 0.3173 / n));
  // Normal and shear draws are independent streams.
  double cov = 0;
  for (int k = 0; k < n; ++k) cov += (a.first[k] - mn.mean) * (a.second[k] - ms.mean);
  EXPECT_LT(std::abs(cov / (n * mn.sd * ms.sd)), 4 / std::sqrt(n));
  // Another seed gives other strengths, same distribution.
  s.seed = 43;
  const auto c = draw_strengths(s, n, false);
  int same = 0;
  for (int k = 0; k < n; ++k) same += c.first[k] == a.first[k];
  EXPECT_EQ(same, 0);
  EXPECT_NEAR(moments(c.first).mean, 10, 4 * 2 / std::sqrt(n));
  // sd = 0: every bond has the mean.
  s.normal_sd = 0, s.shear_sd = 0;
  const auto fixed = draw_strengths(s, 100, false);
  for (int k = 0; k < 100; ++k) {
    EXPECT_EQ(fixed.first[k], 10);
    EXPECT_EQ(fixed.second[k], 5);
  }
}

// A cubic lattice of touching balls: 10 x 10 x 4 balls, 3 x 10 x 10 x 4 - (10 x 4 x 2 + 10 x 10)
// = 1020 bonds. Removing 20 % removes round(0.2 x 1020) = 204 of them; the same seed picks the
// same bonds, another seed others.
std::vector<PairKey> removed_after(double fraction, std::uint64_t seed, int& bonds, int& removed) {
  const double r = 1e-3, u = 1e-7;
  BallInput in;
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 10; ++i) {
        in.x.push_back({i * (2 * r - u), j * (2 * r - u), k * (2 * r - u)});
        in.r.push_back(r);
      }
  EngineSettings s = plain_settings(0, 0, 0, 1e-4);
  s.ball_law = linear_bonded(1e30, 1e30, 0.5);
  Engine e(s, in, {});
  e.set_timestep(kDt);
  bonds = e.bond_contacts();
  removed = e.remove_bonds(fraction, seed);
  e.cycle(1);
  std::vector<PairKey> keys;
  for (const auto& c : e.contacts())
    if (c.bond == kRemoved) keys.push_back(pair_key(c.gi, c.gj));
  std::sort(keys.begin(), keys.end());
  return keys;
}

TEST(BondsEngine, RemovingAFractionOfBondsIsExactAndReproducibleForASeed) {
  int bonds = 0, removed = 0;
  const auto a = removed_after(0.2, 11, bonds, removed);
  ASSERT_EQ(bonds, 1020);
  EXPECT_EQ(removed, 204);
  EXPECT_EQ(a.size(), 204u);
  int bonds_b = 0, removed_b = 0;
  EXPECT_EQ(removed_after(0.2, 11, bonds_b, removed_b), a);
  const auto c = removed_after(0.2, 12, bonds_b, removed_b);
  EXPECT_EQ(c.size(), 204u);
  EXPECT_NE(c, a);
  EXPECT_EQ(removed_after(0.5, 11, bonds_b, removed_b).size(), 510u);
}

}  // namespace
}  // namespace dem
