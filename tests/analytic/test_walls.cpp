// Ball-wall contacts (SPEC 2, 6) against hand-computed overlaps and forces: platen face,
// platen rim, cylinder; series stiffness; wall stress; wall motion and deletion.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <tuple>

#include "kernels/walls.hpp"
#include "protocol/scene_setup.hpp"
#include "support/physics_setup.hpp"

namespace dem {
namespace {

using namespace dem::testing;

constexpr double kR = 1e-3;

TEST(Walls, PlatenFaceOverlapAndForce) {
  const double kw = 2e8, u = 3e-6;
  // Bottom platen at z = 0 facing +z; ball centre at z = R - u, off-axis but within the disc.
  Engine e(plain_settings(1e6, 0, 0), BallInput{{{2e-3, 1e-3, kR - u}}, {kR}},
           {platen("bottom", {0, 0, 0}, {0, 0, 1}, 5e-3, kw)});
  e.set_timestep(1e-9);
  e.cycle(1);
  const Measurements m = e.measure();
  ASSERT_EQ(m.walls[0].contacts, 1);
  EXPECT_NEAR(m.walls[0].force[2], -kw * u, 1e-9 * kw * u);  // ball pushes the platen down
  EXPECT_NEAR(m.walls[0].normal, kw * u, 1e-9 * kw * u);
  EXPECT_NEAR(m.walls[0].stress, kw * u / (std::numbers::pi * 5e-3 * 5e-3), 1e-6);
  // Force on the ball (before damping) equals kw u upwards.
  auto f = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), e.particles().f);
  EXPECT_NEAR(f(0, 2), kw * u, 1e-9 * kw * u);
  EXPECT_NEAR(f(0, 0), 0.0, 1e-12);
}

TEST(Walls, PlatenRimUsesTheShortestLineToTheWall) {
  // Disc radius 1 mm at z = 0; ball beyond the rim at rho = 1.5 mm, z = 0.5 mm.
  const double kw = 1e7, rho = 1.5e-3, z = 0.5e-3;
  const double dist = std::hypot(rho - 1e-3, z);
  Engine e(plain_settings(1e6, 0, 0), BallInput{{{rho, 0, z}}, {kR}},
           {platen("bottom", {0, 0, 0}, {0, 0, 1}, 1e-3, kw)});
  e.set_timestep(1e-9);
  e.cycle(1);
  const Measurements m = e.measure();
  ASSERT_EQ(m.walls[0].contacts, 1);
  const double f = kw * (kR - dist);
  EXPECT_NEAR(m.walls[0].force[0], -f * (rho - 1e-3) / dist, 1e-9 * f);
  EXPECT_NEAR(m.walls[0].force[2], -f * z / dist, 1e-9 * f);
}

TEST(Walls, NoContactBehindOrBeyondAPlaten) {
  Engine e(plain_settings(1e6, 0, 0), BallInput{{{0, 0, kR + 1e-6}, {3e-3, 0, 0.5e-3}}, {kR, kR}},
           {platen("bottom", {0, 0, 0}, {0, 0, 1}, 1e-3, 1e7)});
  e.set_timestep(1e-9);
  e.cycle(1);
  EXPECT_EQ(e.measure().walls[0].contacts, 0);
}

// The platen is a thin disc: a ball that went round the rim to its back face is pushed
// away from that face, and its overlap changes continuously as it moves back under the disc
// (a one-sided platen met it with an overlap of its whole radius and shot it off, the F1
// "blow-up").
TEST(Walls, PlatenIsAThinDiscTouchedFromBehindWithAContinuousOverlapAroundTheRim) {
  WallParams w;
  w.active = 1;
  w.radius = 7.3e-3;  // the V11 platen, facing -z at z = 0 (a top platen)
  w.n[2] = -1;
  const double r = 0.988e-3, behind = 0.48e-3;  // centre 0.48 mm above the top platen
  const WallContact out = wall_contact(w, V3{7.3e-3 + 1e-9, 0, behind}, r);
  const WallContact in = wall_contact(w, V3{7.3e-3 - 1e-9, 0, behind}, r);
  ASSERT_TRUE(out.touching && in.touching);
  EXPECT_NEAR(out.overlap, r - behind, 1e-8);
  EXPECT_NEAR(in.overlap, r - behind, 1e-8);
  EXPECT_NEAR(in.n.z, -1, 1e-12);  // ball centre -> wall: down, the ball is pushed up (away)
  // In front of the disc nothing changed: overlap r - d, normal towards the disc.
  const WallContact front = wall_contact(w, V3{1e-3, 0, -(r - 2e-6)}, r);
  EXPECT_NEAR(front.overlap, 2e-6, 1e-12);
  EXPECT_NEAR(front.n.z, 1, 1e-12);
  // Through the engine: the back-face contact pulls on the platen (negative normal load).
  const double kw = 1e7, u = 2e-6;
  Engine e(plain_settings(1e6, 0, 0), BallInput{{{0, 0, -(kR - u)}}, {kR}},
           {platen("bottom", {0, 0, 0}, {0, 0, 1}, 5e-3, kw)});
  e.set_timestep(1e-9);
  e.cycle(1);
  const Measurements m = e.measure();
  ASSERT_EQ(m.walls[0].contacts, 1);
  EXPECT_NEAR(m.walls[0].normal, -kw * u, 1e-9 * kw * u);
  auto f = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), e.particles().f);
  EXPECT_NEAR(f(0, 2), -kw * u, 1e-9 * kw * u);  // pushed further down, away from the disc
}

TEST(Walls, CylinderOverlapForceAndStress) {
  const double kw = 5e7, rc = 5e-3, u = 4e-6, h = 10e-3;
  // Ball against the inside of the cylinder at 45 degrees in the x-y plane.
  const double rho = rc - kR + u;
  Engine e(plain_settings(1e6, 0, 0),
           BallInput{{{rho / std::sqrt(2.0), rho / std::sqrt(2.0), 5e-3}}, {kR}},
           {cylinder("lateral", rc, h, kw)});
  e.set_timestep(1e-9);
  e.cycle(1);
  const Measurements m = e.measure();
  ASSERT_EQ(m.walls[0].contacts, 1);
  EXPECT_NEAR(m.walls[0].force[0], kw * u / std::sqrt(2.0), 1e-9 * kw * u);
  EXPECT_NEAR(m.walls[0].force[1], kw * u / std::sqrt(2.0), 1e-9 * kw * u);
  EXPECT_NEAR(m.walls[0].stress, kw * u / (2 * std::numbers::pi * rc * h), 1e-6);
}

TEST(Walls, SeriesStiffnessOfBallAndWall) {
  Scene scene;
  scene.material.kn = 2e7;
  scene.material.ks = 1e7;
  WallSettings w;
  w.name = "top";
  w.kn = 2e8;
  w.ks = 1e7;
  scene.walls.push_back(w);
  const auto walls = scene_walls(scene);
  EXPECT_NEAR(walls[0].law.kn, 2e7 * 2e8 / 2.2e8, 1e-6);
  EXPECT_NEAR(walls[0].law.ks, 0.5e7, 1e-6);
  EXPECT_NEAR(ball_contact_law(scene).kn, 1e7, 1e-6);  // two equal balls: k / 2
  scene.contact.stiffness = "contact";
  EXPECT_EQ(scene_walls(scene)[0].law.kn, 2e8);
  EXPECT_EQ(ball_contact_law(scene).kn, 2e7);
}

TEST(Walls, PrescribedMotionAndDeletion) {
  WallState top = platen("top", {0, 0, 10e-3}, {0, 0, -1}, 5e-3, 1e7);
  top.velocity = {0, 0, -0.1};
  WallState cyl = cylinder("lateral", 5e-3, 10e-3, 1e7);
  cyl.radial_velocity = 0.2;
  Engine e(plain_settings(1e6, 0, 0), BallInput{{{0, 0, 5e-3}}, {kR}}, {top, cyl});
  e.set_timestep(1e-6);
  e.cycle(100);
  EXPECT_NEAR(e.walls()[0].point[2], 10e-3 - 0.1 * 1e-4, 1e-12);
  EXPECT_NEAR(e.walls()[1].radius, 5e-3 + 0.2 * 1e-4, 1e-12);
  // A deleted wall stops acting: a ball pressed into it feels nothing afterwards.
  Engine g(plain_settings(1e6, 0, 0), BallInput{{{0, 0, kR - 1e-6}}, {kR}},
           {platen("bottom", {0, 0, 0}, {0, 0, 1}, 5e-3, 1e7)});
  g.set_timestep(1e-9);
  g.cycle(1);
  EXPECT_EQ(g.measure().walls[0].contacts, 1);
  g.remove_wall("bottom");
  g.cycle(1);
  EXPECT_EQ(g.measure().walls[0].contacts, 0);
  auto f = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), g.particles().f);
  EXPECT_EQ(f(0, 2), 0.0);
  EXPECT_THROW(g.remove_wall("nope"), std::invalid_argument);
}

// The integrator's pre-check (wall_may_touch) skips wall_contact only where there is no
// contact: balls placed at overlaps of +-1e-15 ... +-1e-3 ball radii from a platen's face,
// its rim and a cylinder, tilted platens and off-centre axes included. Every touching ball
// must pass the pre-check, and the pre-check must reject the balls clearly clear of a wall
// (the point of it).
TEST(Walls, PreCheckNeverSkipsATouchingBall) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double r = 0.94e-3;
  const double gaps[] = {-1e-3, -1e-6, -1e-9, -1e-12, -1e-15, 0, 1e-15, 1e-12, 1e-9, 1e-6, 1e-3};
  int touching = 0, rejected_far = 0, far = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    WallParams platen;
    platen.type = kPlaten;
    platen.active = 1;
    const V3 c{unit(rng) * 1e-2, unit(rng) * 1e-2, 5e-2 + unit(rng) * 1e-2};
    V3 n{unit(rng) * 0.3, unit(rng) * 0.3, 1.0};
    n = (1.0 / norm(n)) * n;
    platen.p[0] = c.x, platen.p[1] = c.y, platen.p[2] = c.z;
    platen.n[0] = n.x, platen.n[1] = n.y, platen.n[2] = n.z;
    platen.radius = 13e-3;
    WallParams cyl;
    cyl.type = kCylinder;
    cyl.active = 1;
    cyl.p[0] = c.x, cyl.p[1] = c.y, cyl.p[2] = 0;
    cyl.radius = 13e-3;
    cyl.height = 0.1;
    // Two unit vectors in the platen plane.
    const V3 t1 = (1.0 / norm(cross(n, V3{1, 0, 0}))) * cross(n, V3{1, 0, 0});
    const V3 t2 = cross(n, t1);
    const double phi = 3.14159 * unit(rng);
    const V3 in_plane = std::cos(phi) * t1 + std::sin(phi) * t2;
    for (const double g : gaps) {
      const double side = trial % 2 ? 1.0 : -1.0;
      const double d = side * r * (1 - g);  // overlap g r at the face
      const V3 face = c + (0.5 * platen.radius * std::fabs(unit(rng))) * in_plane + d * n;
      // At the rim: the centre at distance r (1 - g) from the rim circle, at angle theta.
      const double theta = 1.5 * unit(rng);
      const V3 rim = c + platen.radius * in_plane +
                     (r * (1 - g)) * (std::cos(theta) * in_plane + std::sin(theta) * n);
      const double rho = cyl.radius - r * (1 - g);  // overlap g r with the cylinder
      const V3 side_ball{c.x + rho * std::cos(phi), c.y + rho * std::sin(phi), 0.05};
      // (Beyond the rim the pre-check may pass a ball near the plane: it is conservative.)
      for (const auto& [wall, x, clear_if_apart] :
           {std::tuple{platen, face, true}, std::tuple{platen, rim, false},
            std::tuple{cyl, side_ball, true}}) {
        const bool contact = wall_contact(wall, x, r).touching;
        touching += contact;
        if (contact) {
          ASSERT_TRUE(wall_may_touch(wall, x, r))
              << "trial " << trial << ", overlap " << g << " r, wall type " << wall.type;
        }
        if (clear_if_apart && g <= -1e-6) {  // clear of the wall by 1e-6 r or more
          ++far;
          rejected_far += !wall_may_touch(wall, x, r);
        }
      }
    }
  }
  EXPECT_GE(touching, 2000 * 3 * 4);  // overlaps of 1e-12 r and more touch
  EXPECT_EQ(rejected_far, far);
}

}  // namespace
}  // namespace dem
