// Verification (docs/verification.md): Chung & Ooi (Granular Matter 13, 2011) tests 1 and 2,
// elastic normal impacts with the published material parameters, run from their scene files
// in configs/verification/ the way `dem run` builds them, compared with Hertz theory for the
// scene's own values (nothing tuned per test):
//   d_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5),  t_c = 2.8683 (m*^2 / (R* E*^2 v))^(1/5)
// to 1 %, and the rebound speed (restitution 1) to 0.1 %.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "impact_run.hpp"
#include "verification_table.hpp"

namespace dem {
namespace {

using namespace dem::test;

void check_hertz(const char* test, const char* material, double m_star, double r_star,
                 double e_star, double v, double rebound, const ImpactResult& r) {
  const double d_max = std::pow(15 * m_star * v * v / (16 * e_star * std::sqrt(r_star)), 0.4);
  const double t_c = 2.8683 * std::pow(m_star * m_star / (r_star * e_star * e_star * v), 0.2);
  record({test, "hertz-mindlin", material, v, "largest overlap, m", r.max_overlap, d_max,
          0.01 * d_max});
  record({test, "hertz-mindlin", material, v, "contact duration, s", r.duration, t_c, 0.01 * t_c});
  record({test, "hertz-mindlin", material, v, "rebound speed / impact speed", rebound, 1.0, 0.001});
}

TEST(ChungOoi, Test1SphereSphereNormalImpactMatchesHertz) {
  const Scene s = load_scene_file(verification_scene("chung_ooi_1_sphere_sphere.toml"));
  ASSERT_EQ(s.balls.size(), 2u);
  const double r = s.balls[0].radius, v = s.balls[0].velocity[0];
  const double nu = s.material.poisson_ratio;
  const double e_star = s.material.youngs_modulus / (2 * (1 - nu * nu));
  const ImpactResult out = run_pair_impact(s);
  // Momentum goes over to the ball at rest: its speed is the rebound.
  check_hertz("chung_ooi_1", "glass", ball_mass(s, r) / 2, r / 2, e_star, v, out.v[1][0] / v, out);
}

// Aluminium alloy on a platen of the same alloy (the scene) and magnesium alloy on a rigid
// plane (E 40 GPa, nu 0.35, rho 1800 kg/m^3, the plane 1000 times stiffer).
TEST(ChungOoi, Test2SphereWallNormalImpactMatchesHertz) {
  struct Material {
    const char* name;
    std::vector<std::string> sets;
  };
  for (const Material& m :
       {Material{"aluminium alloy", {}},
        Material{"magnesium alloy",
                 {"material.youngs_modulus=4.0e10", "material.poisson_ratio=0.35",
                  "material.density=1800.0", "wall[0].youngs_modulus=4.0e13"}}}) {
    const Scene s = load_scene_file(verification_scene("chung_ooi_2_sphere_wall.toml"), m.sets);
    ASSERT_EQ(s.balls.size(), 1u);
    ASSERT_EQ(s.walls.size(), 1u);
    const double r = s.balls[0].radius, v = -s.balls[0].velocity[2];
    const double nu = s.material.poisson_ratio, e = s.material.youngs_modulus;
    const double nu_w = s.walls[0].poisson_ratio.value_or(nu);
    const double e_w = s.walls[0].youngs_modulus.value_or(e);
    const double e_star = 1.0 / ((1 - nu * nu) / e + (1 - nu_w * nu_w) / e_w);
    const ImpactResult out = run_wall_impact(s);
    check_hertz("chung_ooi_2", m.name, ball_mass(s, r), r, e_star, v, out.v[0][2] / v, out);
  }
}

}  // namespace
}  // namespace dem
