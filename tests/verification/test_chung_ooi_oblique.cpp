// Verification (docs/verification.md): Chung & Ooi (Granular Matter 13, 2011) tests 4-8,
// the oblique and spinning impacts, with Hertz-Mindlin and the published materials, from
// configs/verification/chung_ooi_{4..8}_*.toml with the swept inputs as --set overrides.
// Where the contact slides throughout (|s0| >= 7/2 mu (1 + e) vn), the tangential velocity
// change and the spin after the impact are rigid-body theory's (rigid_body_impact.hpp);
// below that the Mindlin no-slip law has no closed form and the rows are recorded for the
// figures only. Every run also checks the normal restitution (oblique_impact_check.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "oblique_impact_check.hpp"

namespace dem {
namespace {

using namespace dem::test;

struct Material {
  const char* name;
  std::vector<std::string> sets;
};

// A ball material as --set overrides; `rigid_wall`: the plane's modulus is 1000 times.
Material material(const char* name, double e, double nu, double rho, bool rigid_wall) {
  Material m{
      name,
      {"material.youngs_modulus=" + std::to_string(e),
       "material.poisson_ratio=" + std::to_string(nu), "material.density=" + std::to_string(rho)}};
  if (rigid_wall) m.sets.push_back("wall[0].youngs_modulus=" + std::to_string(1000 * e));
  return m;
}

Scene scene(const char* file, std::vector<std::string> sets) {
  return load_scene_file(verification_scene(file), sets);
}

std::vector<std::string> plus(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

TEST(ChungOoi, Test4ObliqueImpactAtConstantSpeedOverIncidentAngles) {
  for (int deg = 5; deg <= 85; deg += 5) {
    const double a = deg * std::numbers::pi / 180, v = 3.9;
    const Scene s = scene("chung_ooi_4_oblique_angle.toml",
                          {vec_set("ball[0].velocity", v * std::sin(a), 0, -v * std::cos(a))});
    check_wall_impact({"chung_ooi_4", "hertz-mindlin", "aluminium oxide", double(deg)}, s);
  }
}

TEST(ChungOoi, Test5ObliqueImpactAtConstantNormalSpeedOverTangentialSpeeds) {
  for (const Material& m :
       {Material{"steel", {}}, material("polyethylene", 1.0e9, 0.4, 1400.0, true)}) {
    for (double x : {0.1, 0.5, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 12.0, 14.0}) {
      const double vn = 5.0, mu = 0.3;  // the scene's
      const Scene s = scene("chung_ooi_5_oblique_tangential.toml",
                            plus(m.sets, {vec_set("ball[0].velocity", x * mu * vn, 0, -vn)}));
      check_wall_impact({"chung_ooi_5", "hertz-mindlin", m.name, x}, s);
    }
  }
}

TEST(ChungOoi, Test6SpinningSphereOnAPlane) {
  for (const Material& m :
       {Material{"aluminium alloy", {}}, material("nylon", 2.5e9, 0.4, 1000.0, true)}) {
    for (double w : {0.175, 0.5, 1.0, 2.0, 3.0, 4.0, 5.0, 7.0, 10.0, 14.0, 21.0}) {
      const Scene s =
          scene("chung_ooi_6_spin_wall.toml", plus(m.sets, {vec_set("ball[0].spin", 0, w, 0)}));
      check_wall_impact({"chung_ooi_6", "hertz-mindlin", m.name, w}, s);
    }
  }
}

TEST(ChungOoi, Test7TwoSpinningSpheres) {
  for (const Material& m :
       {Material{"aluminium alloy", {}}, material("copper", 1.2e11, 0.35, 8900.0, false)}) {
    for (double w : {0.175, 0.5, 1.0, 2.0, 3.0, 5.0, 7.0, 10.0, 15.0, 22.0}) {
      const Scene s =
          scene("chung_ooi_7_spin_spheres.toml",
                plus(m.sets, {vec_set("ball[0].spin", 0, 0, w), vec_set("ball[1].spin", 0, 0, w)}));
      check_pair_impact({"chung_ooi_7", "hertz-mindlin", m.name, w}, s);
    }
  }
}

TEST(ChungOoi, Test8ObliqueImpactOfTwoSpheres) {
  for (const Material& m :
       {Material{"aluminium alloy", {}}, material("nylon", 2.5e9, 0.4, 1000.0, false)}) {
    for (double vt : {0.01, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0}) {
      const Scene s = scene("chung_ooi_8_oblique_spheres.toml",
                            plus(m.sets, {vec_set("ball[0].velocity", 0.2, vt, 0),
                                          vec_set("ball[1].velocity", -0.2, -vt, 0)}));
      check_pair_impact({"chung_ooi_8", "hertz-mindlin", m.name, vt}, s);
    }
  }
}

}  // namespace
}  // namespace dem
