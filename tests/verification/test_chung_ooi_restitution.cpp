// Verification (docs/verification.md): Chung & Ooi (Granular Matter 13, 2011) test 3, the
// normal impact of a sphere on a rigid plane at 3.9 m/s with restitution coefficients 0.2 to
// 1, aluminium oxide and cast iron, from configs/verification/chung_ooi_3_restitution.toml.
// The rebound speed is e x 3.9 m/s to 0.5 % of it: the Tsuji damping of
// kernels/contact/hertz_mindlin.hpp gives the restitution independently of speed and
// material.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "impact_run.hpp"
#include "verification_table.hpp"

namespace dem {
namespace {

using namespace dem::test;

struct Material {
  const char* name;
  std::vector<std::string> sets;  // --set of the scene for this material
};

const Material kAluminiumOxide{"aluminium oxide", {}};
const Material kCastIron{"cast iron",
                         {"material.youngs_modulus=1.0e11", "material.poisson_ratio=0.25",
                          "material.density=7000.0", "wall[0].youngs_modulus=1.0e14"}};

TEST(ChungOoi, Test3ReboundSpeedIsTheRestitutionCoefficient) {
  for (const Material& m : {kAluminiumOxide, kCastIron}) {
    for (double e : {0.2, 0.4, 0.6, 0.8, 1.0}) {
      std::vector<std::string> sets = m.sets;
      sets.push_back("material.restitution=" + std::to_string(e));
      const Scene s = load_scene_file(verification_scene("chung_ooi_3_restitution.toml"), sets);
      const double v = -s.balls[0].velocity[2];
      const ImpactResult r = run_wall_impact(s);
      record({"chung_ooi_3", "hertz-mindlin", m.name, e, "rebound speed / impact speed",
              r.v[0][2] / v, e, 0.005 * e});
    }
  }
}

}  // namespace
}  // namespace dem
