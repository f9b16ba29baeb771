// Incremental shear force (SPEC 5.1): kept in the contact plane under rigid rotation,
// capped by the Coulomb limit, and continuous across neighbour-list rebuilds.
#include <gtest/gtest.h>

#include "support/physics_setup.hpp"

namespace dem {
namespace {

using namespace dem::testing;

constexpr double kR = 1e-3, kK = 1e6, kOverlap = 2e-6;

// Two touching balls along x; ball 1 slides along +y at speed vs for `steps` steps.
Engine sheared_pair(double mu, double vs, int steps) {
  Engine e(plain_settings(kK, kK, mu), BallInput{{{0, 0, 0}, {2 * kR - kOverlap, 0, 0}}, {kR, kR}},
           {});
  e.set_timestep(1e-7);
  for (int s = 0; s < steps; ++s) {
    e.set_positions({{0, 0, 0}, {2 * kR - kOverlap, 0, 0}});
    e.set_velocities({{0, 0, 0}, {0, vs, 0}});
    e.set_angular_velocities({{0, 0, 0}, {0, 0, 0}});
    e.cycle(1);
  }
  return e;
}

TEST(Shear, IncrementIsMinusKsTimesSlidingDisplacement) {
  const double vs = 1e-3;
  Engine e = sheared_pair(1e9, vs, 10);
  const auto c = e.contacts();
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(c[0].shear[1] / (-kK * vs * 1e-7 * 10), 1.0, 1e-9);
  EXPECT_NEAR(c[0].force[0] / (kK * kOverlap), 1.0, 1e-9);
}

TEST(Shear, RigidRotationOfATouchingPairKeepsItsMagnitude) {
  Engine e = sheared_pair(1e9, 1e-3, 10);
  const double fs0 = norm3(e.contacts()[0].shear);
  ASSERT_GT(fs0, 0);
  // Rotate the pair rigidly about z (perpendicular to n) and about x (along n) at 200 rad/s.
  for (const Vec3 omega : {Vec3{0, 0, 200.0}, Vec3{200.0, 0, 0}, Vec3{50.0, 80.0, 120.0}}) {
    double angle_x = 0;
    const double dt = e.timestep();
    const double wn = norm3(omega);
    for (int s = 0; s < 400; ++s) {
      angle_x += wn * dt;
      // Positions on a rotating arm: centre 0, arm along the rotated x axis.
      const Vec3 axis{omega[0] / wn, omega[1] / wn, omega[2] / wn};
      const double c = std::cos(angle_x), si = std::sin(angle_x);
      const Vec3 ex{1, 0, 0};
      const double ad = axis[0];
      const Vec3 cr{0, axis[2], -axis[1]};  // axis x ex
      Vec3 arm;
      for (int a = 0; a < 3; ++a) arm[a] = ex[a] * c + cr[a] * si + axis[a] * ad * (1 - c);
      const double half = 0.5 * (2 * kR - kOverlap);
      const Vec3 xi{-half * arm[0], -half * arm[1], -half * arm[2]};
      const Vec3 xj{half * arm[0], half * arm[1], half * arm[2]};
      auto vel = [&](const Vec3& x) {
        return Vec3{omega[1] * x[2] - omega[2] * x[1], omega[2] * x[0] - omega[0] * x[2],
                    omega[0] * x[1] - omega[1] * x[0]};
      };
      e.set_positions({xi, xj});
      e.set_velocities({vel(xi), vel(xj)});
      e.set_angular_velocities({omega, omega});
      e.cycle(1);
      const auto contact = e.contacts();
      ASSERT_EQ(contact.size(), 1u);
      EXPECT_NEAR(norm3(contact[0].shear) / fs0, 1.0, 1e-9) << "step " << s;
      // ... and stays in the contact plane.
      const double along = contact[0].shear[0] * arm[0] + contact[0].shear[1] * arm[1] +
                           contact[0].shear[2] * arm[2];
      EXPECT_LT(std::abs(along), 1e-9 * fs0);
    }
  }
}

TEST(Shear, CoulombLimitIsNeverExceeded) {
  const double mu = 0.3;
  Engine e(plain_settings(kK, kK, mu), BallInput{{{0, 0, 0}, {2 * kR - kOverlap, 0, 0}}, {kR, kR}},
           {});
  e.set_timestep(1e-7);
  bool reached = false;
  for (int s = 0; s < 2000; ++s) {
    // Sliding in a changing direction with a varying overlap.
    const double u = kOverlap * (1.0 + 0.5 * std::sin(s * 0.01));
    e.set_positions({{0, 0, 0}, {2 * kR - u, 0, 0}});
    e.set_velocities({{0, 0, 0}, {0, 0.1 * std::cos(s * 0.003), 0.1 * std::sin(s * 0.002)}});
    e.set_angular_velocities({{0, 0, 0}, {0, 0, 0}});
    e.cycle(1);
    const auto c = e.contacts();
    ASSERT_EQ(c.size(), 1u);
    const double fn = c[0].force[0];
    const double fs = std::hypot(c[0].force[1], c[0].force[2]);
    EXPECT_LE(fs, mu * fn * (1 + 1e-12)) << "step " << s;
    if (fs > mu * fn * (1 - 1e-9)) reached = true;
  }
  EXPECT_TRUE(reached) << "the test never drove the contact to slip";
}

// A compressed periodic lattice with shear history: forced rebuilds every step must not
// change anything.
TEST(Shear, HistoryIsContinuousAcrossForcedRebuilds) {
  BallInput balls;
  const double r = 1e-3, pitch = 2 * r - 2e-6;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) {
        balls.x.push_back({i * pitch, j * pitch, k * pitch});
        balls.r.push_back(r);
        balls.v.push_back({1e-2 * ((i + 2 * j) % 3 - 1.0), 1e-2 * ((k + j) % 2 - 0.5), 0.0});
      }
  EngineSettings s = plain_settings(kK, 0.7 * kK, 0.4, 2e-4);
  s.periodic = {true, true, true};
  s.box_lo = {-0.5 * pitch, -0.5 * pitch, -0.5 * pitch};
  s.box_hi = {3.5 * pitch, 3.5 * pitch, 3.5 * pitch};
  Engine a(s, balls, {}), b(s, balls, {});
  a.set_timestep(2e-7);
  b.set_timestep(2e-7);
  for (int step = 0; step < 300; ++step) {
    a.cycle(1);
    b.force_rebuild();
    b.cycle(1);
  }
  EXPECT_GT(b.neighbour_builds(), a.neighbour_builds() + 250);
  const auto ca = a.contacts(), cb = b.contacts();
  ASSERT_EQ(ca.size(), cb.size());
  ASSERT_FALSE(ca.empty());
  double max_shear = 0;
  for (std::size_t k = 0; k < ca.size(); ++k) {
    EXPECT_EQ(ca[k].i, cb[k].i);
    EXPECT_EQ(ca[k].j, cb[k].j);
    for (int q = 0; q < 3; ++q) EXPECT_EQ(ca[k].shear[q], cb[k].shear[q]);
    max_shear = std::max(max_shear, norm3(ca[k].shear));
  }
  EXPECT_GT(max_shear, 0.0);
  const auto xa = a.positions(), xb = b.positions();
  for (std::size_t i = 0; i < xa.size(); ++i)
    for (int q = 0; q < 3; ++q) EXPECT_EQ(xa[i][q], xb[i][q]);
}

}  // namespace
}  // namespace dem
