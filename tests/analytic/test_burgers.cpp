// Burgers viscoelastic contact (SPEC 5.4): creep and relaxation closed forms of one contact
// driven directly and through the engine, the Maxwell and standard-solid limits, a stiff
// Kelvin element, the elastic limit, the shear element's frame invariance, the modified
// model (elastic compression) and the critical timestep of SPEC 4.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "support/contact_driver.hpp"
#include "support/held_pair.hpp"
#include "support/physics_setup.hpp"

namespace dem {
namespace {

using namespace dem::testing;

// Km, Cm, Kk, Ck with the three creep terms of the same size over ten retardation times:
// 1/Km = 1e-7, 1/Kk = 2e-7, t/Cm = 2e-7 m/N at t = 10 tau, tau = Ck/Kk = 2 ms.
constexpr double kKm = 1e7, kCm = 1e5, kKk = 5e6, kCk = 1e4;
constexpr double kTau = kCk / kKk;

using DefaultLaw = BurgersLaw<false, false, false>;
using DefaultBondedLaw = BurgersLaw<false, false, true>;
using ModifiedBondedLaw = BurgersLaw<true, false, true>;

struct Params {
  double km, cm, kk, ck;
  BurgersParams burgers() const { return burgers_params(km, cm, kk, ck); }
};
constexpr Params kBase{kKm, kCm, kKk, kCk};

template <class Law>
Law burgers_law(const Params& normal, const Params& shear, double mu = 1e9) {
  Law law;
  law.normal.compression = normal.burgers();
  law.normal.tension = normal.burgers();
  law.shear.params = shear.burgers();
  law.mu = static_cast<Real>(mu);
  if constexpr (Law::kBonds) {
    law.bonds.strength.normal_mean = 1e30;
    law.bonds.strength.shear_mean = 1e30;
  }
  return law;
}

// Creep compliance J(t) = 1/Km + t/Cm + (1 - exp(-t Kk/Ck))/Kk (SPEC 5.4).
double creep_compliance(const Params& p, double t) {
  return 1 / p.km + t / p.cm + (1 - std::exp(-t * p.kk / p.ck)) / p.kk;
}

// Relaxation modulus of the Burgers model: the force for a unit step displacement.
// From u = J * f in Laplace form, F(s) = Km (s + Kk/Ck) / ((s + r1)(s + r2)) for a unit
// step, with r1 r2 = Km Kk/(Cm Ck) and r1 + r2 = Kk/Ck + Km/Ck + Km/Cm, so
//   G(t) = Km [(Kk/Ck - r1) e^{-r1 t} - (Kk/Ck - r2) e^{-r2 t}] / (r2 - r1),  G(0) = Km.
double relaxation_modulus(const Params& p, double t) {
  const double sum = p.kk / p.ck + p.km / p.ck + p.km / p.cm;
  const double prod = p.km * p.kk / (p.cm * p.ck);
  const double root = std::sqrt(sum * sum - 4 * prod);
  const double r1 = 0.5 * (sum - root), r2 = 0.5 * (sum + root);
  const double a = p.kk / p.ck;
  return p.km * ((a - r1) * std::exp(-r1 * t) - (a - r2) * std::exp(-r2 * t)) / (r2 - r1);
}

// SPEC 5.4 step coefficients, written out here (not taken from kernels/contact/burgers.hpp).
struct Coefficients {
  double a, b, c, d;
};
Coefficients coefficients(const Params& p, double dt) {
  Coefficients k;
  k.a = 1 + p.kk * dt / (2 * p.ck);
  k.b = 1 - p.kk * dt / (2 * p.ck);
  k.c = dt / (2 * p.ck * k.a) + 1 / p.km + dt / (2 * p.cm);
  k.d = dt / (2 * p.ck * k.a) - 1 / p.km + dt / (2 * p.cm);
  return k;
}

const V3 kX{1, 0, 0};

// Force-controlled creep of one compressed contact of the default law: each step the
// overlap increment that makes f(t+1) = f0 is solved from the SPEC update with the state
// (f, uk) the law stored, and the law is then stepped with it. Returns the overlap after
// steps 1..N; `force_error` is the largest |fn - f0| / f0 the law returned.
std::vector<double> force_controlled_creep(const Params& p, double f0, double dt, int steps,
                                           double& force_error) {
  ContactDriver<DefaultLaw> d(burgers_law<DefaultLaw>(p, p), dt);
  const Coefficients k = coefficients(p, dt);
  std::vector<double> u(steps);
  double overlap = 0;
  force_error = 0;
  for (int s = 0; s < steps; ++s) {
    const double f = host_value(d.history().n.f), uk = host_value(d.history().n.uk);
    overlap += k.c * f0 - (1 - k.b / k.a) * uk + k.d * f;
    const V3 force = d.force(contact_geometry(kX, overlap));
    force_error = std::max(force_error, std::abs(force.x - f0) / f0);
    u[s] = overlap;
  }
  return u;
}

// Overlap u0 applied at the first step and held: the normal force after steps 1..N.
std::vector<double> held_overlap_force(const Params& p, double u0, double dt, int steps) {
  ContactDriver<DefaultLaw> d(burgers_law<DefaultLaw>(p, p), dt);
  std::vector<double> f(steps);
  for (int s = 0; s < steps; ++s) f[s] = d.force(contact_geometry(kX, u0)).x;
  return f;
}

// The centred update treats the displacement samples as piecewise linear: a step applied
// at the first update is a ramp over [0, dt], whose response is the step response delayed
// by dt/2 to second order. The relaxation checks compare at t - dt/2.
double max_relaxation_error(const std::vector<double>& f, double u0, double dt,
                            double (*modulus)(const Params&, double), const Params& p) {
  double err = 0;
  for (std::size_t s = 0; s < f.size(); ++s) {
    const double t = (s + 1) * dt - 0.5 * dt;
    err = std::max(err, std::abs(f[s] - u0 * modulus(p, t)) / (p.km * u0));
  }
  return err;
}

TEST(BurgersElement, CreepUnderConstantForceFollowsTheCreepCompliance) {
  const double f0 = 1.0, dt = kTau / 1000;
  const int steps = 10000;  // ten retardation times
  double force_error = 0;
  const auto u = force_controlled_creep(kBase, f0, dt, steps, force_error);
  EXPECT_LT(force_error, 1e-9);
  double err = 0;
  for (int s = 0; s < steps; ++s) {
    const double t = (s + 1) * dt;
    err = std::max(err, std::abs(u[s] / (f0 * creep_compliance(kBase, t)) - 1));
  }
  EXPECT_LT(err, 5e-3);  // SPEC: within 0.5 %; measured 1.1e-3 (first step)
  // Ten retardation times: the Kelvin element is fully stretched and the Maxwell dashpot
  // flows; a factor two on any term is far outside the 0.5 %.
  EXPECT_NEAR(u.back() / (f0 * (1 / kKm + 10 * kTau / kCm + (1 - std::exp(-10.0)) / kKk)), 1.0,
              1e-4);
}

// Engine set-up for force-controlled creep: gravity is one body force on every ball, so
// the loaded contact is between a ball resting on a (stiff, linear) bottom platen and a
// second ball on top of it. The top ball's weight m g is the constant contact force. The
// density is scaled by 100 (SPEC 4) so the step is 10 times longer; the inertial error
// m u''/(m g) is still about m/(Kk tau^2) ~ 6e-5, and the load transient (the ball
// oscillating on the Maxwell spring, period 2 pi sqrt(m/Km) = 66 us) is damped by local
// damping 0.7 within a few periods, much shorter than tau = 2 ms. Local damping only acts on
// the unbalanced force, which vanishes in the quasi-static creep. The top ball starts at the
// overlap f0/Km of the instantaneous response (a new contact is loaded by its initial overlap
// in one step), which keeps the transient small; the samples start at t = 1 ms.
struct CreepSample {
  double t, overlap;  // s since the contact formed, m
};
std::vector<CreepSample> engine_gravity_creep(const Params& p, double duration, double& f0) {
  const double r = 1e-3, g = 9.81, kw = 1e7, scaling = 100;
  const double m = scaling * ball_mass(r);
  f0 = m * g;  // 11 mN
  EngineSettings s = plain_settings(0, 0, 0);
  s.density *= scaling;
  s.ball_law = burgers_law<DefaultLaw>(p, p);
  s.gravity = {0, 0, -g};
  s.local_damping = 0.7;
  const double zb = r - 2 * m * g / kw;
  Engine e(s, BallInput{{{0, 0, zb}, {0, 0, zb + 2 * r - f0 / p.km}}, {r, r}},
           {platen("bottom", {0, 0, 0}, {0, 0, 1}, 0.01, kw)});
  const double dt = 2e-6;
  if (!(dt < 0.5 * e.critical_timestep(false).t_crit)) {
    ADD_FAILURE() << "dt " << dt << " above half the critical step";
    return {};
  }
  e.set_timestep(dt);
  // Contact forces of a step are computed at its start time (e.time() - dt after it).
  double t_load = -1;
  for (int step = 0; step < 1000 && t_load < 0; ++step) {
    e.cycle(1);
    if (!e.contacts().empty()) t_load = e.time() - dt;
  }
  if (t_load < 0) {
    ADD_FAILURE() << "the balls never touched";
    return {};
  }
  std::vector<CreepSample> out;
  while (e.time() - dt - t_load < duration) {
    e.cycle(20);
    const double t = e.time() - dt - t_load;
    const auto c = e.contacts();
    if (c.size() != 1u) {
      ADD_FAILURE() << c.size() << " ball-ball contacts at t = " << t;
      return {};
    }
    if (t >= 0.5 * kTau) out.push_back({t, c[0].overlap});
  }
  return out;
}

TEST(BurgersEngine, CreepOfABallRestingOnAnotherUnderGravityFollowsTheCompliance) {
  double f0 = 0;
  const auto u = engine_gravity_creep(kBase, 10 * kTau, f0);
  double err = 0;
  for (const CreepSample& c : u)
    err = std::max(err, std::abs(c.overlap / (f0 * creep_compliance(kBase, c.t)) - 1));
  EXPECT_GT(u.size(), 400u);
  EXPECT_LT(err, 5e-3);  // measured 1.6e-5
}

TEST(BurgersElement, RelaxationUnderHeldDisplacementIsTwoExponentials) {
  const double u0 = 1e-6, dt = 8e-6;  // fast root 1568/s, slow root 31.9/s
  const int steps = 12000;            // three slow relaxation times
  const auto f = held_overlap_force(kBase, u0, dt, steps);
  EXPECT_LT(max_relaxation_error(f, u0, dt, relaxation_modulus, kBase), 1e-4);  // measured 1.4e-5
  // Both exponentials matter: the force after one fast time is far from either alone.
  EXPECT_LT(f.back() / (kKm * u0), 0.02);
  EXPECT_NEAR(f[0] / (kKm * u0), 1.0, 0.01);  // instantaneous Maxwell spring
}

// Through the engine: two balls held at a fixed overlap (tests/support/held_pair.hpp), the
// contact handed to the law with the overlap u0 and loaded by it in the first step.
TEST(BurgersEngine, RelaxationOfAHeldPairIsTwoExponentials) {
  const double u0 = 1e-6, dt = 8e-6;
  HeldPair pair(LinearLaw{}, dt, u0);
  pair.engine().set_ball_law(burgers_law<DefaultLaw>(kBase, kBase));
  double err = 0;
  for (int s = 1; s <= 1000; ++s) {
    const double fn = pair.normal_force(pair.step(u0));
    const double expected = u0 * relaxation_modulus(kBase, s * dt - 0.5 * dt);
    err = std::max(err, std::abs(fn - expected) / (kKm * u0));
  }
  EXPECT_LT(err, 1e-4);
}

// The held pair of the engine under a law from the start: the normal force after steps
// 1..N at the overlap u0 (loaded by it in the first step).
std::vector<double> engine_held_overlap_force(const BallLaw& law, double u0, double dt, int steps) {
  HeldPair pair(law, dt, u0);
  std::vector<double> f(steps);
  for (int s = 0; s < steps; ++s) f[s] = pair.normal_force(pair.step(u0));
  return f;
}

double maxwell_modulus(const Params& p, double t) { return p.km * std::exp(-p.km * t / p.cm); }
double standard_solid_modulus(const Params& p, double t) {
  const double k = p.km + p.kk;
  return p.km * (p.kk / k + p.km / k * std::exp(-k * t / p.ck));
}

TEST(BurgersElement, StiffKelvinSpringGivesTheMaxwellResponse) {
  Params p = kBase;
  p.kk = 1e6 * kKm;  // Kelvin element rigid (dt Kk/Ck = 2e4 below: the stiff regime)
  const double u0 = 1e-6, dt = 2e-5;
  const auto f = held_overlap_force(p, u0, dt, 2500);  // five Maxwell times Cm/Km
  EXPECT_LT(max_relaxation_error(f, u0, dt, maxwell_modulus, p), 1e-4);
  double force_error = 0;
  const auto u = force_controlled_creep(p, 1.0, dt, 2500, force_error);
  double err = 0;
  for (std::size_t s = 0; s < u.size(); ++s) {
    const double t = (s + 1) * dt;
    err = std::max(err, std::abs(u[s] / (1 / p.km + t / p.cm) - 1));
  }
  EXPECT_LT(err, 5e-3);  // measured 1e-3: the Maxwell flow lags dt/2 (first step)
}

TEST(BurgersElement, RigidMaxwellDashpotGivesTheStandardSolidResponse) {
  Params p = kBase;
  p.cm = 1e30;
  const double u0 = 1e-6, dt = kTau / 1000;
  const auto f = held_overlap_force(p, u0, dt, 5000);
  EXPECT_LT(max_relaxation_error(f, u0, dt, standard_solid_modulus, p), 1e-4);
  // Relaxes to the series stiffness Km Kk/(Km + Kk), not to zero.
  EXPECT_NEAR(f.back() / (u0 * kKm * kKk / (kKm + kKk)), 1.0, 1e-6);
  double force_error = 0;
  const auto u = force_controlled_creep(p, 1.0, dt, 10000, force_error);
  double err = 0;
  for (std::size_t s = 0; s < u.size(); ++s) {
    const double t = (s + 1) * dt;
    err = std::max(err, std::abs(u[s] / (1 / p.km + (1 - std::exp(-t / kTau)) / p.kk) - 1));
  }
  EXPECT_LT(err, 5e-3);
}

// The two limits through the engine: a held pair (relaxation) and a ball resting on
// another under gravity (creep), each with the limit law from the start.
TEST(BurgersEngine, StiffKelvinSpringGivesTheMaxwellResponseOfTwoBalls) {
  Params p = kBase;
  p.kk = 1e6 * kKm;  // Kelvin element rigid (dt Kk/Ck = 4e4 for the held pair)
  const double u0 = 1e-6, dt = 4e-5;
  const auto f = engine_held_overlap_force(burgers_law<DefaultLaw>(p, p), u0, dt, 500);
  // Two Maxwell times Cm/Km: a single exponential (at 0.6 ms it is 0.94 Km u0, the
  // Burgers set with Kk = 5e6 is at 0.57 Km u0).
  EXPECT_LT(max_relaxation_error(f, u0, dt, maxwell_modulus, p), 1e-4);  // measured 1e-6
  EXPECT_NEAR(f.back() / (u0 * maxwell_modulus(p, 500 * dt - 0.5 * dt)), 1.0, 1e-3);
  double f0 = 0;
  const auto u = engine_gravity_creep(p, 2 * kCm / kKm, f0);
  double err = 0;
  for (const CreepSample& c : u)
    err = std::max(err, std::abs(c.overlap / (f0 * (1 / p.km + c.t / p.cm)) - 1));
  EXPECT_GT(u.size(), 400u);
  EXPECT_LT(err, 5e-3);  // measured 8.5e-5
  // The dashpot flowed: three times the instantaneous overlap after two Maxwell times.
  ASSERT_FALSE(u.empty());
  EXPECT_GT(u.back().overlap * kKm / f0, 2.9);
}

TEST(BurgersEngine, RigidMaxwellDashpotGivesTheStandardSolidResponseOfTwoBalls) {
  Params p = kBase;
  p.cm = 1e30;
  const double u0 = 1e-6, dt = kTau / 250;
  // 18 relaxation times Ck/(Km + Kk).
  const auto f = engine_held_overlap_force(burgers_law<DefaultLaw>(p, p), u0, dt, 1500);
  EXPECT_LT(max_relaxation_error(f, u0, dt, standard_solid_modulus, p), 1e-4);  // 1.2e-5
  // Relaxes to the series stiffness Km Kk/(Km + Kk), not to zero.
  EXPECT_NEAR(f.back() / (u0 * kKm * kKk / (kKm + kKk)), 1.0, 1e-6);
  double f0 = 0;
  const auto u = engine_gravity_creep(p, 10 * kTau, f0);
  double err = 0;
  for (const CreepSample& c : u)
    err = std::max(
        err, std::abs(c.overlap / (f0 * (1 / p.km + (1 - std::exp(-c.t / kTau)) / p.kk)) - 1));
  EXPECT_GT(u.size(), 400u);
  EXPECT_LT(err, 5e-3);  // measured 4e-5
  // Bounded creep: the overlap settles at f0 (1/Km + 1/Kk), three times f0/Km.
  ASSERT_FALSE(u.empty());
  EXPECT_NEAR(u.back().overlap / (f0 * (1 / kKm + 1 / kKk)), 1.0, 1e-3);
}

TEST(BurgersElement, StiffKelvinStepStaysFiniteAndBelowTheElasticLimit) {
  const double dt = kTau / 500;
  Params p = kBase;
  p.ck = 1e-3 * p.kk * dt;  // dt Kk/Ck = 1e3 (retardation time dt/1000)
  for (const double u0 : {1e-6, -1e-6}) {
    ContactDriver<DefaultBondedLaw> d(burgers_law<DefaultBondedLaw>(p, p), dt);
    d.bond();
    double u = 0;
    double worst = 0;
    for (int s = 0; s < 2000; ++s) {
      // Held for 1000 steps, then released to zero and held again.
      u = s < 1000 ? u0 : 0.0;
      const double fn = d.force(contact_geometry(kX, u)).x;
      ASSERT_TRUE(std::isfinite(fn)) << "step " << s;
      worst = std::max(worst, std::abs(fn) / (kKm * std::abs(u0)));
    }
    EXPECT_LE(worst, 1.0 + 1e-12) << "u0 " << u0;
  }
}

// The default model's normal force written out (SPEC 5.4): one Burgers element per side of
// U = 0, each starting relaxed when the contact enters its side, advanced by the overlap
// increment on its side.
struct ReferenceNormal {
  ReferenceBurgers compression, tension;
  double u_prev = 0;

  double step(double u, double dt) {
    double f;
    if (u > 0) {
      if (u_prev <= 0) compression.relax();
      compression.step(u - std::max(u_prev, 0.0), dt);
      f = compression.f;
    } else {
      if (u_prev > 0) tension.relax();
      tension.step(u - std::min(u_prev, 0.0), dt);
      f = tension.f;
    }
    u_prev = u;
    return f;
  }
};

// Through the engine: a bonded pair (bonded at a small overlap) held at +-u0 for 300 steps,
// then at U = 0.
TEST(BurgersEngine, StiffKelvinStepOfABondedPairStaysFiniteAndBelowTheElasticLimit) {
  const double dt = kTau / 500;
  Params p = kBase;
  p.ck = 1e-3 * p.kk * dt;  // dt Kk/Ck = 1e3 (retardation time dt/1000)
  const ReferenceBurgers element{p.km, p.cm, p.kk, p.ck};
  for (const double u0 : {1e-6, -1e-6}) {
    HeldPair pair(burgers_law<DefaultBondedLaw>(p, p), dt, 1e-7);
    ASSERT_EQ(pair.bond(), 1);
    ReferenceNormal ref{element, element};
    double worst = 0, ref_err = 0;
    int bond = -1;
    for (int s = 0; s < 600; ++s) {
      const ContactRecord c = pair.step(s < 300 ? u0 : 0.0);
      const double fn = pair.normal_force(c);
      ASSERT_TRUE(std::isfinite(fn)) << "step " << s;
      worst = std::max(worst, std::abs(fn) / (kKm * std::abs(u0)));
      ref_err = std::max(ref_err, std::abs(fn - ref.step(c.overlap, dt)) / (kKm * 1e-6));
      bond = c.bond;
    }
    EXPECT_EQ(bond, kBonded) << "u0 " << u0;
    EXPECT_LE(worst, 1.0 + 1e-12) << "u0 " << u0;
    EXPECT_LT(ref_err, 1e-9) << "u0 " << u0;  // measured 1e-14
    // The stiff Kelvin element takes its share at once: the largest force is the first
    // step's u0/C, C ~ 1/Km + 1/Kk (a third of the elastic limit), not Km u0.
    EXPECT_NEAR(worst * kKm * coefficients(p, dt).c, 1.0, 1e-9) << "u0 " << u0;
  }
}

TEST(BurgersElement, HugeViscositiesGiveTheElasticLaw) {
  Params c{2e7, 1e30, 3e6, 1e30}, t{4e6, 1e30, 1e6, 1e30};
  DefaultBondedLaw law = burgers_law<DefaultBondedLaw>(c, c);
  law.normal.tension = t.burgers();
  ContactDriver<DefaultBondedLaw> d(law, 1e-6);
  d.bond();
  double err = 0;
  for (int s = 0; s < 400; ++s) {
    // Through compression and tension and back, with uneven increments.
    const double u = 1e-6 * std::sin(0.05 * s) + 3e-7 * std::cos(0.17 * s);
    const double fn = d.force(contact_geometry(kX, u)).x;
    const double k = u > 0 ? c.km : t.km;
    err = std::max(err, std::abs(fn - k * u) / (c.km * 1e-6));
  }
  EXPECT_LT(err, 1e-9);
}

struct Rotation {
  double m[3][3];
};
// Rotation by 0.9 rad about the unit axis (1, 2, 2)/3 (Rodrigues).
Rotation test_rotation() {
  const double ax[3] = {1 / 3.0, 2 / 3.0, 2 / 3.0}, th = 0.9;
  Rotation rot;
  const double c = std::cos(th), si = std::sin(th);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int k = 3 - i - j;
      const double skew = i == j ? 0 : ((j - i + 3) % 3 == 1 ? -1 : 1) * ax[k];
      rot.m[i][j] = c * (i == j) + si * skew + (1 - c) * ax[i] * ax[j];
    }
  return rot;
}
V3 rotate(const Rotation& rot, V3 v) {
  const auto& r = rot.m;
  return V3{r[0][0] * v.x + r[0][1] * v.y + r[0][2] * v.z,
            r[1][0] * v.x + r[1][1] * v.y + r[1][2] * v.z,
            r[2][0] * v.x + r[2][1] * v.y + r[2][2] * v.z};
}
Vec3 rotate(const Rotation& rot, const Vec3& v) {
  const V3 w = rotate(rot, V3{v[0], v[1], v[2]});
  return {w.x, w.y, w.z};
}

TEST(BurgersShear, SameLawPerComponentAndFrameInvariant) {
  const double dt = kTau / 200, overlap = 1e-6;
  const Params shear{3e6, 4e4, 2e6, 6e3};
  const DefaultLaw law = burgers_law<DefaultLaw>(kBase, shear);
  ContactDriver<DefaultLaw> a(law, dt), b(law, dt);
  const Rotation rot = test_rotation();
  ReferenceBurgers ry{shear.km, shear.cm, shear.kk, shear.ck};
  ReferenceBurgers rz = ry;
  double comp_err = 0, frame_err = 0, scale = 0;
  for (int s = 0; s < 2000; ++s) {
    const double t = s * dt;
    // Shear velocity in the contact plane (y, z) plus a normal part that must not matter.
    const V3 v{0.3e-4, 1e-4 * std::sin(600 * t), 0.5e-4 * std::cos(250 * t) + 0.2e-4};
    const V3 fa = a.force(contact_geometry(kX, overlap, v));
    const V3 fb = b.force(contact_geometry(rotate(rot, kX), overlap, rotate(rot, v)));
    // The shear force on the second entity is the element force for the displacement
    // -v_s dt of each component.
    ry.step(-v.y * dt, dt);
    rz.step(-v.z * dt, dt);
    scale = std::max(scale, std::hypot(ry.f, rz.f));
    comp_err = std::max({comp_err, std::abs(fa.y - ry.f), std::abs(fa.z - rz.f)});
    const V3 fr = rotate(rot, fa);
    frame_err =
        std::max({frame_err, std::abs(fb.x - fr.x), std::abs(fb.y - fr.y), std::abs(fb.z - fr.z)});
    const double sa = std::hypot(fa.y, fa.z), sb = norm(b.stored_shear());
    frame_err = std::max(frame_err, std::abs(sa - sb));
  }
  ASSERT_GT(scale, 0);
  EXPECT_LT(comp_err / scale, 1e-9);
  EXPECT_LT(frame_err / scale, 1e-9);
}

// Through the engine: a bonded pair held at a fixed overlap and sheared by ball 1's
// prescribed velocity (tangential part varying, a normal part that must not matter), and
// the same pair rigidly rotated (positions and velocities) in a second engine.
TEST(BurgersEngine, ShearOfABondedPairIsTheSameLawPerComponentAndFrameInvariant) {
  const double dt = kTau / 200, overlap = 1e-6;
  const Params shear{3e6, 4e4, 2e6, 6e3};
  const DefaultBondedLaw law = burgers_law<DefaultBondedLaw>(kBase, shear);
  const Rotation rot = test_rotation();
  HeldPair a(law, dt, overlap), b(law, dt, overlap, rotate(rot, Vec3{1, 0, 0}));
  ASSERT_EQ(a.bond(), 1);
  ASSERT_EQ(b.bond(), 1);
  ReferenceBurgers ry{shear.km, shear.cm, shear.kk, shear.ck};
  ReferenceBurgers rz = ry;
  double comp_err = 0, magnitude_err = 0, frame_err = 0, scale = 0;
  for (int s = 0; s < 1000; ++s) {
    const double t = s * dt;
    const Vec3 v{0.3e-4, 1e-4 * std::sin(600 * t), 0.5e-4 * std::cos(250 * t) + 0.2e-4};
    const ContactRecord ca = a.step(overlap, v);
    const ContactRecord cb = b.step(overlap, rotate(rot, v));
    // Force on ball 1: the element force for the displacement -v_s dt of each component.
    ry.step(-v[1] * dt, dt);
    rz.step(-v[2] * dt, dt);
    const double fs = std::hypot(ry.f, rz.f);
    scale = std::max(scale, fs);
    comp_err = std::max({comp_err, std::abs(ca.force[1] - ry.f), std::abs(ca.force[2] - rz.f),
                         std::abs(ca.shear[0]), std::abs(ca.shear[1] - ry.f),
                         std::abs(ca.shear[2] - rz.f)});
    // The rotated pair: the same |Fs| (the force less its normal part, and the stored
    // shear), the force and stored shear vectors rotated.
    const double fnb = b.normal_force(cb);
    const Vec3 fsb{cb.force[0] - fnb * b.axis()[0], cb.force[1] - fnb * b.axis()[1],
                   cb.force[2] - fnb * b.axis()[2]};
    magnitude_err =
        std::max({magnitude_err, std::abs(norm3(fsb) - fs), std::abs(norm3(cb.shear) - fs)});
    const Vec3 fr = rotate(rot, ca.force), sr = rotate(rot, ca.shear);
    for (int k = 0; k < 3; ++k)
      frame_err =
          std::max({frame_err, std::abs(cb.force[k] - fr[k]), std::abs(cb.shear[k] - sr[k])});
    EXPECT_NEAR(fnb, a.normal_force(ca), 1e-9 * kKm * overlap) << "step " << s;
  }
  ASSERT_GT(scale, 0);
  EXPECT_LT(comp_err / scale, 1e-9);       // measured 4e-14
  EXPECT_LT(magnitude_err / scale, 1e-9);  // measured 5e-14
  EXPECT_LT(frame_err / scale, 1e-9);      // measured 6e-15
}

TEST(ModifiedBurgers, ElasticInCompressionBurgersInTension) {
  const double ec = 3e7, dt = kTau / 200;
  ModifiedBondedLaw law = burgers_law<ModifiedBondedLaw>(kBase, kBase);
  law.normal.ec = static_cast<Real>(ec);
  law.normal.compression = Params{1e3, 1, 1e3, 1}.burgers();  // unused by the modified model
  ContactDriver<ModifiedBondedLaw> d(law, dt);
  d.bond();
  ReferenceBurgers ref{kKm, kCm, kKk, kCk};
  double compression_err = 0, tension_err = 0, relax_err = 0;
  double u_prev = 0;
  int tension_steps = 0;
  for (int s = 0; s < 2400; ++s) {
    // Compression ramp and hold (no creep), tension held at -u0 (relaxation), compression
    // again, tension again.
    double u;
    if (s < 200)
      u = 2e-6 * (s + 1) / 200.0;
    else if (s < 600)
      u = 2e-6;
    else if (s < 1600)
      u = -1e-6;
    else if (s < 2000)
      u = 1e-6;
    else
      u = -5e-7 - 1e-10 * (s - 2000);
    const double fn = d.force(contact_geometry(kX, u)).x;
    if (u > 0) {
      compression_err = std::max(compression_err, std::abs(fn - ec * u) / (ec * 1e-6));
      ref.relax();
    } else {
      if (u_prev > 0) ref.relax();  // the tensile element starts relaxed at U = 0
      ref.step(u - std::min(u_prev, 0.0), dt);
      tension_err = std::max(tension_err, std::abs(fn - ref.f) / (kKm * 1e-6));
      if (s >= 600 && s < 1600) {
        // Held tension: the closed-form relaxation of the tensile Burgers set.
        const double t = (s - 600 + 1) * dt - 0.5 * dt;
        relax_err =
            std::max(relax_err, std::abs(fn + 1e-6 * relaxation_modulus(kBase, t)) / (kKm * 1e-6));
        ++tension_steps;
      }
    }
    u_prev = u;
  }
  EXPECT_EQ(d.bond_state(), kBonded);
  EXPECT_EQ(tension_steps, 1000);
  EXPECT_LT(compression_err, 1e-12);
  EXPECT_LT(tension_err, 1e-9);
  EXPECT_LT(relax_err, 1e-4);
}

// Through the engine: a bonded pair (bonded at a small overlap) driven through compression
// (ramp, hold), held tension, compression and a tension ramp.
TEST(ModifiedBurgersEngine, BondedPairIsElasticInCompressionBurgersInTension) {
  const double ec = 3e7, dt = kTau / 200;
  ModifiedBondedLaw law = burgers_law<ModifiedBondedLaw>(kBase, kBase);
  law.normal.ec = static_cast<Real>(ec);
  law.normal.compression = Params{1e3, 1, 1e3, 1}.burgers();  // unused by the modified model
  HeldPair pair(law, dt, 1e-8);
  ASSERT_EQ(pair.bond(), 1);
  ReferenceBurgers ref{kKm, kCm, kKk, kCk};
  double compression_err = 0, tension_err = 0, relax_err = 0;
  double u_prev = 0;
  int compression_steps = 0, tension_steps = 0, held_steps = 0, bond = -1;
  for (int s = 0; s < 1200; ++s) {
    double target;
    if (s < 100)
      target = 2e-6 * (s + 1) / 100.0;
    else if (s < 300)
      target = 2e-6;
    else if (s < 800)
      target = -1e-6;
    else if (s < 1000)
      target = 1e-6;
    else
      target = -5e-7 - 1e-9 * (s - 1000);
    const ContactRecord c = pair.step(target);
    const double fn = pair.normal_force(c), u = c.overlap;
    if (u > 0) {
      compression_err = std::max(compression_err, std::abs(fn - ec * u) / (ec * 1e-6));
      ref.relax();
      ++compression_steps;
    } else {
      if (u_prev > 0) ref.relax();  // the tensile element starts relaxed at U = 0
      ref.step(u - std::min(u_prev, 0.0), dt);
      tension_err = std::max(tension_err, std::abs(fn - ref.f) / (kKm * 1e-6));
      ++tension_steps;
      if (s >= 300 && s < 800) {
        // Held tension: the closed-form relaxation of the tensile Burgers set.
        const double t = (s - 300 + 1) * dt - 0.5 * dt;
        relax_err =
            std::max(relax_err, std::abs(fn + 1e-6 * relaxation_modulus(kBase, t)) / (kKm * 1e-6));
        ++held_steps;
      }
    }
    bond = c.bond;
    u_prev = u;
  }
  EXPECT_EQ(bond, kBonded);
  EXPECT_EQ(compression_steps, 500);
  EXPECT_EQ(tension_steps, 700);
  EXPECT_EQ(held_steps, 500);
  EXPECT_LT(compression_err, 1e-12);  // measured 0
  EXPECT_LT(tension_err, 1e-9);       // measured 4e-15
  EXPECT_LT(relax_err, 1e-4);         // measured 2.1e-5
}

// SPEC 4: the step is limited by the instantaneous stiffness, the Maxwell spring (Ec in
// compression for the modified model); the Kelvin spring is deliberately the stiffest
// parameter, so using it would change the estimate.
TEST(BurgersTimestep, CriticalStepUsesTheInstantaneousStiffness) {
  const double r = 1e-3, u = 1e-6, m = ball_mass(r), inertia = 0.4 * m * r * r;
  const double l = r - 0.5 * u;
  const Params c{2e7, 1e5, 1e9, 1e4}, t{5e6, 1e5, 1e9, 1e4}, sh{4e6, 1e5, 1e9, 1e4};
  auto expected = [&](double kn, double ks) {
    return std::min(std::sqrt(m / (kn + ks)), std::sqrt(inertia / (ks * l * l)));
  };
  BallInput pair{{{0, 0, 0}, {2 * r - u, 0, 0}}, {r, r}};
  {
    DefaultLaw law = burgers_law<DefaultLaw>(c, sh);
    law.normal.tension = t.burgers();
    EngineSettings s = plain_settings(0, 0, 0);
    s.ball_law = law;
    Engine e(s, pair, {});
    EXPECT_NEAR(e.critical_timestep(false).t_crit / expected(c.km, sh.km), 1.0, 1e-9);
  }
  {
    ModifiedBondedLaw law = burgers_law<ModifiedBondedLaw>(Params{1e5, 1e5, 1e9, 1e4}, sh);
    law.normal.tension = t.burgers();
    law.normal.ec = 3e7;
    EngineSettings s = plain_settings(0, 0, 0);
    s.ball_law = law;
    Engine e(s, pair, {});
    EXPECT_NEAR(e.critical_timestep(false).t_crit / expected(3e7, sh.km), 1.0, 1e-9);
    // Bonded and pulled into tension, the larger of the two springs still limits (the
    // contact may return to compression in one step).
    ASSERT_EQ(e.bond_contacts(), 1);
    e.set_positions({{0, 0, 0}, {2 * r + u, 0, 0}});
    e.set_timestep(1e-8);
    e.cycle(1);
    ASSERT_EQ(e.contacts().size(), 1u);
    EXPECT_NEAR(e.critical_timestep(false).t_crit /
                    std::min(std::sqrt(m / (3e7 + sh.km)),
                             std::sqrt(inertia / (sh.km * (r - 0) * (r - 0)))),
                1.0, 1e-9);
  }
}

}  // namespace
}  // namespace dem

namespace dem {
namespace {

// The film factor scales all four parameters of the tensile set; the step coefficients of
// the scaled set follow from the unscaled ones (kernels/contact/burgers.hpp, scaled_step).
TEST(BurgersElement, ScaledStepEqualsTheCoefficientsOfTheScaledParameters) {
  const BurgersParams p{1e7, 1e5, 5e6, 1e4};
  const Real dt = 2e-5;
  for (const Real s : {Real(0.013), Real(0.2), Real(1), Real(7.5), Real(310)}) {
    const BurgersStep want = burgers_step_coefficients(p.scaled(s), dt);
    const BurgersStep got = scaled_step(burgers_step_coefficients(p, dt), s);
    EXPECT_NEAR(got.inv_c, want.inv_c, 1e-13 * std::abs(want.inv_c)) << s;
    EXPECT_NEAR(got.d, want.d, 1e-13 * std::abs(want.d)) << s;
    EXPECT_NEAR(got.h_over_a, want.h_over_a, 1e-13 * std::abs(want.h_over_a)) << s;
    EXPECT_NEAR(got.b_over_a, want.b_over_a, 1e-15) << s;
    EXPECT_NEAR(got.kelvin_mix, want.kelvin_mix, 1e-13 * std::abs(want.kelvin_mix)) << s;
  }
}

}  // namespace
}  // namespace dem
