// Verification (docs/verification.md): the linear-spring equivalents of the Chung & Ooi
// tests, from configs/verification/linear_sphere_{wall,sphere}.toml. Closed forms:
// - normal impact, undamped: duration pi sqrt(m*/kn), largest overlap v sqrt(m*/kn),
//   rebound at the impact speed (tests 1, 2);
// - restitution of the dashpot zeta (contact.normal_damping): e = exp(-zeta pi /
//   sqrt(1 - zeta^2)) (test 3);
// - oblique and spinning impacts with ks / kn = 2/7: sticking and sliding regimes of
//   rigid_body_impact.hpp (tests 4-8).
// Tolerances: durations and overlaps 1 % (a step is 0.3-0.4 % of the contact), restitution
// 0.5 %, tangential rows as oblique_impact_check.hpp states.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "oblique_impact_check.hpp"

namespace dem {
namespace {

using namespace dem::test;

constexpr const char* kWall = "linear_sphere_wall.toml";
constexpr const char* kPair = "linear_sphere_sphere.toml";

Scene scene(const char* file, std::vector<std::string> sets = {}) {
  return load_scene_file(verification_scene(file), sets);
}

void check_normal(const char* test, const Scene& s, double m_eff, double v, double rebound,
                  const ImpactResult& r) {
  const double w = std::sqrt(s.material.kn / m_eff);
  record({test, "linear", "kn 1 MN/m", v, "contact duration, s", r.duration, std::numbers::pi / w,
          0.01 * std::numbers::pi / w});
  record(
      {test, "linear", "kn 1 MN/m", v, "largest overlap, m", r.max_overlap, v / w, 0.01 * v / w});
  record({test, "linear", "kn 1 MN/m", v, "rebound speed / impact speed", rebound, 1.0, 0.001});
}

TEST(LinearImpacts, NormalSphereWallAndSphereSphere) {
  const Scene w = scene(kWall);
  const ImpactResult rw = run_wall_impact(w);
  const double m = ball_mass(w, w.balls[0].radius), vw = -w.balls[0].velocity[2];
  check_normal("linear_normal_wall", w, m, vw, rw.v[0][2] / vw, rw);
  const Scene p = scene(kPair);
  const ImpactResult rp = run_pair_impact(p);
  const double vp = p.balls[0].velocity[0] - p.balls[1].velocity[0];
  check_normal("linear_normal_pair", p, 0.5 * m, vp, (rp.v[1][0] - rp.v[0][0]) / vp, rp);
}

TEST(LinearImpacts, RestitutionOfTheDashpot) {
  for (double zeta : {0.05, 0.1, 0.2, 0.3, 0.5}) {
    const Scene s = scene(kWall, {"contact.normal_damping=" + std::to_string(zeta)});
    const double e = std::exp(-zeta * std::numbers::pi / std::sqrt(1 - zeta * zeta));
    const ImpactResult r = run_wall_impact(s);
    record({"linear_restitution", "linear", "kn 1 MN/m", zeta, "rebound speed / impact speed",
            r.v[0][2] / -s.balls[0].velocity[2], e, 0.005 * e});
  }
}

// s0 / (mu vn) from 0.2 (sticking, below 3.5) to 14 (sliding, above 7).
constexpr double kSlipRatios[] = {0.2, 0.5, 1.0, 2.0, 3.0, 3.4, 5.0, 7.2, 8.0, 10.0, 14.0};

TEST(LinearImpacts, ObliqueSphereWall) {
  for (double x : kSlipRatios) {
    const Scene s = scene(kWall, {vec_set("ball[0].velocity", x * 0.3 * 1.0, 0, -1.0)});
    check_wall_impact({"linear_oblique_wall", "linear", "kn 1 MN/m", x}, s);
  }
}

TEST(LinearImpacts, SpinningSphereOnAPlane) {
  for (double x : kSlipRatios) {  // R w = x mu vn
    const Scene s = scene(kWall, {vec_set("ball[0].spin", 0, x * 0.3 * 1.0 / 0.01, 0)});
    check_wall_impact({"linear_spin_wall", "linear", "kn 1 MN/m", x}, s);
  }
}

TEST(LinearImpacts, ObliqueSphereSphere) {
  for (double x : kSlipRatios) {  // slip 2 vt = x mu vn, vn = 2 m/s
    const double vt = 0.5 * x * 0.3 * 2.0;
    const Scene s = scene(kPair, {vec_set("ball[0].velocity", 1.0, vt, 0),
                                  vec_set("ball[1].velocity", -1.0, -vt, 0)});
    check_pair_impact({"linear_oblique_pair", "linear", "kn 1 MN/m", x}, s);
  }
}

TEST(LinearImpacts, TwoSpinningSpheres) {
  for (double x : kSlipRatios) {  // slip 2 R w = x mu vn
    const double w = 0.5 * x * 0.3 * 2.0 / 0.01;
    const Scene s =
        scene(kPair, {vec_set("ball[0].spin", 0, 0, w), vec_set("ball[1].spin", 0, 0, w)});
    check_pair_impact({"linear_spin_pair", "linear", "kn 1 MN/m", x}, s);
  }
}

}  // namespace
}  // namespace dem
