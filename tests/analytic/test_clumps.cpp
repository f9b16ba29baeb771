// Rigid clumps (SPEC 2; engine make_clumps, kernels/clump_motion.hpp): torque-free motion,
// rest on a platen under gravity, and no contacts inside a clump.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "clump/clump_template.hpp"
#include "kernels/quaternion.hpp"
#include "support/physics_setup.hpp"

namespace dem {
namespace {

using testing::norm3;
using testing::plain_settings;
using testing::platen;

// Member balls of a template, rotated by the unit quaternion q and placed at `at`.
BallInput placed(const ClumpTemplate& t, const Vec3& at) {
  BallInput in;
  for (const ClumpMember& m : t.members) {
    in.x.push_back({at[0] + m.offset[0], at[1] + m.offset[1], at[2] + m.offset[2]});
    in.r.push_back(m.radius);
  }
  return in;
}

double member_distance(const Engine& e, int a, int b) {
  const auto x = e.positions();
  return std::hypot(x[a][0] - x[b][0], x[a][1] - x[b][1], x[a][2] - x[b][2]);
}

// The orientation step as written before its early stop: always four fixed-point passes.
Quat four_pass_orientation(Quat q, V3 L, V3 inv_inertia, double dt, V3& omega) {
  omega = angular_velocity(q, L, inv_inertia);
  for (int k = 0; k < 4; ++k)
    omega =
        angular_velocity(normalised(from_rotation_vector(0.5 * dt * omega) * q), L, inv_inertia);
  return normalised(from_rotation_vector(dt * omega) * q);
}

bool same_bits(double a, double b) { return std::signbit(a) == std::signbit(b) && a == b; }

// advance_orientation stops its fixed-point passes once the mid-step orientation repeats;
// that must give the four-pass result to the bit at every rotation per step, from creeping
// (|omega| dt 1e-10, where it stops after two passes) to fast tumbling (1e-1, where all four
// run), for anisotropic bodies and for rotations about a body axis (zero components).
TEST(Clumps, OrientationStepEqualsFourPassesBitForBit) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> gauss;
  const double dt = 3.5e-5;
  for (int decade = -10; decade <= -1; ++decade)
    for (int trial = 0; trial < 400; ++trial) {
      Quat q = normalised(Quat{gauss(rng), gauss(rng), gauss(rng), gauss(rng)});
      const V3 inv_inertia{1.0, 1.0 + 0.5 * std::abs(gauss(rng)), 0.3 + std::abs(gauss(rng))};
      V3 axis{gauss(rng), gauss(rng), gauss(rng)};
      if (trial % 4 == 0) {  // about a body axis, from the identity orientation
        q = Quat{1, 0, 0, 0};
        axis = V3{0, 0, 1};
      }
      const double rate = std::pow(10.0, decade) / dt / norm(axis);  // rad/s
      const V3 L{rate * axis.x / inv_inertia.x, rate * axis.y / inv_inertia.y,
                 rate * axis.z / inv_inertia.z};
      V3 omega{}, omega_ref{};
      const Quat got = advance_orientation(q, L, inv_inertia, dt, omega);
      const Quat want = four_pass_orientation(q, L, inv_inertia, dt, omega_ref);
      ASSERT_TRUE(same_bits(got.w, want.w) && same_bits(got.x, want.x) &&
                  same_bits(got.y, want.y) && same_bits(got.z, want.z))
          << "|omega| dt 1e" << decade << ", trial " << trial;
      ASSERT_TRUE(same_bits(omega.x, omega_ref.x) && same_bits(omega.y, omega_ref.y) &&
                  same_bits(omega.z, omega_ref.z))
          << "|omega| dt 1e" << decade << ", trial " << trial;
    }
}

// A three-member clump (all principal moments different) spun about a non-principal axis in
// free space: the angular momentum is conserved to rounding, the kinetic energy to the
// integrator's (bounded, time-reversible) error, and the members stay rigidly placed while
// the body tumbles (torque-free precession).
TEST(Clumps, TorqueFreeClumpConservesAngularMomentumAndEnergy) {
  const double R = 1e-3;
  const ClumpTemplate t{
      {{R, {0, 0, 0}}, {0.7 * R, {1.2 * R, 0, 0}}, {0.5 * R, {0, 0.9 * R, 0.4 * R}}}};
  Engine e(plain_settings(1e6, 0, 0, /*skin=*/0.1), placed(t, {0, 0, 0}), {});
  e.make_clumps({{0, 1, 2}});
  ASSERT_EQ(e.clump_count(), 1);
  const Vec3 omega{30.0, -55.0, 80.0};  // rad/s, not along a principal axis
  e.set_clump_spin(0, omega);
  const double d01 = member_distance(e, 0, 1), d02 = member_distance(e, 0, 2);
  const ClumpState c0 = e.clumps()[0];
  const double I_max =
      std::max({c0.principal_inertia[0], c0.principal_inertia[1], c0.principal_inertia[2]});
  EXPECT_GT(
      I_max / std::min({c0.principal_inertia[0], c0.principal_inertia[1], c0.principal_inertia[2]}),
      1.5);
  // dt: 1/500 of a turn at |omega|.
  const double w = norm3(omega);
  e.set_timestep(2 * std::numbers::pi / w / 500);
  e.cycle(1);
  const double ke0 = e.measure().kinetic_energy;
  const Vec3 L0 = e.clumps()[0].angular_momentum;
  double ke_min = ke0, ke_max = ke0;
  Vec3 omega_start = e.clumps()[0].angular_velocity;
  bool tumbled = false;
  for (int k = 0; k < 100; ++k) {  // 100 x 50 steps = 10 turns
    e.cycle(50);
    const double ke = e.measure().kinetic_energy;
    ke_min = std::min(ke_min, ke), ke_max = std::max(ke_max, ke);
    const ClumpState c = e.clumps()[0];
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(c.angular_momentum[a], L0[a], 1e-12 * norm3(L0));
    // The angular velocity wanders in the world frame (precession), unlike L.
    const Vec3& wc = c.angular_velocity;
    if (norm3({wc[0] - omega_start[0], wc[1] - omega_start[1], wc[2] - omega_start[2]}) > 0.05 * w)
      tumbled = true;
  }
  EXPECT_TRUE(tumbled);
  std::printf(
      "torque-free clump: kinetic energy range over 10 turns %.3g (relative, dt = 1/500 turn)\n",
      (ke_max - ke_min) / ke0);
  EXPECT_LT((ke_max - ke_min) / ke0, 1e-5) << "kinetic energy range over 10 turns";
  EXPECT_NEAR(member_distance(e, 0, 1), d01, 1e-12);
  EXPECT_NEAR(member_distance(e, 0, 2), d02, 1e-12);
  // The centre of mass stays put (no force).
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(e.clumps()[0].x[a], c0.x[a], 1e-15);
}

// The C1 two-ball clump lies on a platen under gravity with local damping: at rest, the
// platen carries the clump's weight.
TEST(Clumps, ClumpOnAPlatenCarriesItsWeight) {
  const ClumpTemplate t = two_ball_clump(1e-3, 2.0 / 3.0);
  EngineSettings s = plain_settings(1e5, 0, 0);
  s.gravity = {0, 0, -9.81};
  s.local_damping = 0.7;
  // Lying in the x-z plane, tilted so that both members' lowest points are 1 um above the
  // platen: the small one is lower by r0 - r1 along the centre line of length d.
  BallInput in = placed(t, {0, 0, 0});
  const double d = t.members[1].offset[2] - t.members[0].offset[2];
  const double tilt = std::asin((in.r[0] - in.r[1]) / d);
  in.x[0] = {0, 0, in.r[0] + 1e-6};
  in.x[1] = {d * std::cos(tilt), 0, in.r[0] + 1e-6 - d * std::sin(tilt)};
  Engine e(s, in, {platen("bottom", {0, 0, 0}, {0, 0, 1}, 0.01, 1e6)});
  e.make_clumps({{0, 1}});
  const double mass = e.clumps()[0].mass;
  e.set_timestep(0.2 * std::sqrt(mass / 1e6));
  e.cycle(100000);
  const Measurements m = e.measure();
  EXPECT_NEAR(m.walls[0].normal / (mass * 9.81), 1.0, 1e-3);
  EXPECT_LT(norm3(e.clumps()[0].v), 1e-6);
  // Both members rest on the platen, and the clump's mass is the 1 mm sphere's
  // (two_ball_clump keeps the volume).
  EXPECT_EQ(m.walls[0].contacts, 2);
  EXPECT_NEAR(mass, testing::ball_mass(1e-3), 1e-12 * mass);
}

// Members of one clump overlap but never form a contact; members of two clumps do.
TEST(Clumps, NoContactBetweenMembersOfOneClump) {
  const ClumpTemplate t = two_ball_clump(1e-3, 2.0 / 3.0);
  BallInput in = placed(t, {0, 0, 0});
  const BallInput other = placed(t, {0, 0, 2 * t.members[1].offset[2] + 1.5 * t.members[1].radius});
  in.x.insert(in.x.end(), other.x.begin(), other.x.end());
  in.r.insert(in.r.end(), other.r.begin(), other.r.end());
  // Balls 1 (top of the first) and 2 (bottom of the second) overlap.
  ASSERT_LT(member_distance(Engine(plain_settings(1e5, 0, 0), in, {}), 1, 2), in.r[1] + in.r[2]);
  Engine e(plain_settings(1e5, 0, 0), in, {});
  e.make_clumps({{0, 1}, {2, 3}});
  e.set_timestep(1e-7);
  e.cycle(1);
  EXPECT_EQ(e.contacts().size(), 1u);  // between the clumps only
  for (int k = 0; k < 20; ++k) {
    e.cycle(10);
    for (const ContactRecord& c : e.contacts()) {
      const bool same = (c.i < 2) == (c.j < 2);
      EXPECT_FALSE(same) << "contact " << c.i << "-" << c.j << " inside a clump";
    }
  }
  // The two clumps pushed each other apart.
  EXPECT_GT(e.clumps()[1].v[2], 0.0);
  EXPECT_LT(e.clumps()[0].v[2], 0.0);
  EXPECT_THROW(e.make_clumps({{0}}), std::logic_error);
  Engine f(plain_settings(1e5, 0, 0), in, {});
  EXPECT_THROW(f.make_clumps({{0, 1}, {1, 2}}), std::invalid_argument);
  EXPECT_THROW(f.make_clumps({{0, 7}}), std::invalid_argument);
}

// Clumps keep the engine's determinism: the same clumps on a platen under gravity give
// bit-identical member positions on the Serial and OpenMP backends.
TEST(Clumps, BitIdenticalAcrossBackends) {
  const std::vector<Backend> built = enabled_backends();
  if (std::find(built.begin(), built.end(), Backend::OpenMP) == built.end())
    GTEST_SKIP() << "no OpenMP backend in this build";
  const ClumpTemplate t = two_ball_clump(1e-3, 2.0 / 3.0);
  BallInput in;
  for (int k = 0; k < 6; ++k) {
    const BallInput one = placed(t, {0.9e-3 * (k % 3), 1.1e-3 * (k / 3), 2e-3 + 0.7e-3 * k});
    in.x.insert(in.x.end(), one.x.begin(), one.x.end());
    in.r.insert(in.r.end(), one.r.begin(), one.r.end());
  }
  const auto run = [&](Backend b) {
    EngineSettings s = plain_settings(1e5, 1e4, 0.5);
    s.backend = b;
    s.gravity = {0.3, -0.2, -9.81};
    Engine e(s, in, {platen("bottom", {0, 0, 0}, {0, 0, 1}, 0.02, 1e6)});
    e.make_clumps({{0, 1}, {2, 3}, {4, 5}, {6, 7}, {8, 9}, {10, 11}});
    e.set_timestep(2e-6);
    e.cycle(10000);
    return e.positions();
  };
  const auto serial = run(Backend::Serial), openmp = run(Backend::OpenMP);
  for (std::size_t i = 0; i < serial.size(); ++i)
    for (int a = 0; a < 3; ++a) EXPECT_EQ(serial[i][a], openmp[i][a]) << i << " " << a;
}

}  // namespace
}  // namespace dem
