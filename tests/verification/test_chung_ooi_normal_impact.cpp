// Verification (docs/contact-hertz-mindlin.md): Chung & Ooi (Granular Matter 13, 2011)
// tests 1 and 2, elastic normal impacts with the published material parameters, run from
// their scene files in configs/verification/ the way `dem run` builds them, compared with
// Hertz theory for the scene's own values (nothing tuned per test):
//   d_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5),  t_c = 2.8683 (m*^2 / (R* E*^2 v))^(1/5)
// to 1 %, and the rebound speed (restitution 1) to 0.1 %.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "protocol/timestep_choice.hpp"
#include "run/specimen_stage.hpp"
#include "scene/load_scene.hpp"

namespace dem {
namespace {

std::string scene_path(const char* name) {
  return std::string(DEM_CONFIGS_DIR) + "/verification/" + name;
}

struct Measured {
  double duration = 0, max_overlap = 0, rebound = 0;
};

// `overlap(x)` of the impacting pair from the positions; the run stops when it ends.
template <class Overlap>
Measured impact(const Scene& scene, Overlap overlap, int rebound_ball, int axis) {
  SpecimenBuild b = build_specimen(scene, Backend::Serial, [](const std::string&) {});
  Engine& e = *b.engine;
  choose_timestep(e, scene.timestep, false);
  Measured m;
  bool touched = false;
  int steps = 0;
  for (std::int64_t s = 0; s < scene.run.steps; ++s) {
    e.cycle(1);
    const double u = overlap(e.positions());
    if (u > 0) {
      touched = true, ++steps;
      m.max_overlap = std::max(m.max_overlap, u);
    } else if (touched) {
      break;
    }
  }
  EXPECT_TRUE(touched);
  m.duration = steps * e.timestep();
  m.rebound = e.velocities()[rebound_ball][axis];
  return m;
}

struct Hertz {
  double d_max, t_c;
};

// The comparison as a table row (ctest -L verification -V shows it).
void report(const char* test, const Measured& m, const Hertz& h, double v) {
  std::printf(
      "%s: max overlap %.6e m (Hertz %.6e, %+.3f %%), duration %.6e s (Hertz %.6e, "
      "%+.3f %%), rebound / impact speed %.6f\n",
      test, m.max_overlap, h.d_max, 100 * (m.max_overlap / h.d_max - 1), m.duration, h.t_c,
      100 * (m.duration / h.t_c - 1), m.rebound / v);
}
Hertz hertz(double m_star, double r_star, double e_star, double v) {
  return {std::pow(15 * m_star * v * v / (16 * e_star * std::sqrt(r_star)), 0.4),
          2.8683 * std::pow(m_star * m_star / (r_star * e_star * e_star * v), 0.2)};
}

double ball_mass(const Scene& s, double r) {
  return s.material.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

TEST(ChungOoi, Test1SphereSphereNormalImpactMatchesHertz) {
  const Scene s = load_scene_file(scene_path("chung_ooi_1_sphere_sphere.toml"));
  ASSERT_EQ(s.balls.size(), 2u);
  const double r = s.balls[0].radius, v = s.balls[0].velocity[0];
  const double nu = s.material.poisson_ratio;
  const double e_star = s.material.youngs_modulus / (2 * (1 - nu * nu));
  const Hertz h = hertz(ball_mass(s, r) / 2, r / 2, e_star, v);
  const Measured m = impact(
      s, [&](const std::vector<Vec3>& x) { return 2 * r - (x[1][0] - x[0][0]); }, 1, 0);
  report("Chung & Ooi test 1 (glass sphere-sphere)", m, h, v);
  EXPECT_NEAR(m.max_overlap / h.d_max, 1.0, 0.01) << m.max_overlap << " vs " << h.d_max;
  EXPECT_NEAR(m.duration / h.t_c, 1.0, 0.01) << m.duration << " vs " << h.t_c;
  EXPECT_NEAR(m.rebound / v, 1.0, 0.001);  // momentum goes over to the ball at rest
}

TEST(ChungOoi, Test2SphereWallNormalImpactMatchesHertz) {
  const Scene s = load_scene_file(scene_path("chung_ooi_2_sphere_wall.toml"));
  ASSERT_EQ(s.balls.size(), 1u);
  ASSERT_EQ(s.walls.size(), 1u);
  const double r = s.balls[0].radius, v = -s.balls[0].velocity[2];
  const double nu = s.material.poisson_ratio, e = s.material.youngs_modulus;
  const double e_star = 1.0 / (2 * (1 - nu * nu) / e);  // ball and platen of one alloy
  const Hertz h = hertz(ball_mass(s, r), r, e_star, v);
  const Measured m = impact(
      s, [&](const std::vector<Vec3>& x) { return r - x[0][2]; }, 0, 2);
  report("Chung & Ooi test 2 (aluminium sphere-wall)", m, h, v);
  EXPECT_NEAR(m.max_overlap / h.d_max, 1.0, 0.01) << m.max_overlap << " vs " << h.d_max;
  EXPECT_NEAR(m.duration / h.t_c, 1.0, 0.01) << m.duration << " vs " << h.t_c;
  EXPECT_NEAR(m.rebound / v, 1.0, 0.001);
}

}  // namespace
}  // namespace dem
