// Test helper: one oblique or spinning impact of a verification scene, its measured
// rebound against the closed forms of rigid_body_impact.hpp, as rows of
// docs/verification.md (verification_table.hpp). Tolerances, stated once for every test:
// normal restitution to 0.5 % of e; the tangential velocity change and the spin after the
// impact to 1 % of the closed-form tangential impulse J (and its spin change 5/2 J / (m R),
// with the lever-arm range of record_tangential).
#pragma once

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "impact_run.hpp"
#include "rigid_body_impact.hpp"
#include "verification_table.hpp"

namespace dem::test {

struct Case {
  const char* test;
  const char* law;
  const char* material;
  double x;  // the swept input, as the test's docs entry names it
};

inline std::string vec_set(const char* key, double a, double b, double c) {
  char s[160];
  std::snprintf(s, sizeof s, "%s=[%.17g,%.17g,%.17g]", key, a, b, c);
  return s;
}

// Restitution of the scene's law: the Hertz-Mindlin coefficient, 1 for the undamped linear
// law (the oblique linear scenes have no dashpot).
inline double scene_restitution(const Scene& s) {
  return s.contact.model == "hertz-mindlin" ? s.material.restitution : 1.0;
}

// The spin change: rigid-body theory takes the lever arm R; the engine's is R - U/2 (the
// contact point halfway through the overlap, SPEC 5), so the spin change lies between
// (1 - U_max / (2R)) and 1 times the rigid one: the row's interval is that range widened
// by the 1 %.
inline void record_tangential(const Case& c, const ObliqueImpact& imp, bool linear,
                              double measured_dv, double measured_w, double w0, double spin_sign,
                              double radius, double max_overlap) {
  const bool slides = slides_throughout(imp), sticks = linear && sticks_throughout(imp);
  const char* regime = slides ? "sliding" : sticks ? "sticking" : "partial slip";
  double j = NAN;
  if (slides) j = sliding_impulse_per_mass(imp);
  if (sticks) j = sticking_impulse_per_mass(imp);
  const double scale = std::isnan(j) ? NAN : std::abs(j);
  record({c.test, c.law, c.material, c.x, "tangential velocity change, m/s", measured_dv, j,
          0.01 * scale, regime});
  const double dw = spin_sign * 2.5 * j / radius, lever = max_overlap / (4 * radius);
  record({c.test, c.law, c.material, c.x, "spin after, rad/s", measured_w, w0 + dw * (1 - lever),
          (0.01 + lever) * 2.5 * scale / radius, regime});
}

// Ball 0 on the platen z = 0 (normal +z): tangential along x, spin about y, so the contact
// point moves at vx - R wy.
inline void check_wall_impact(const Case& c, const Scene& s) {
  const BallSettings& b = s.balls.at(0);
  const double r = b.radius, vn = -b.velocity[2], e = scene_restitution(s);
  const ObliqueImpact imp{vn, b.velocity[0] - r * b.spin[1], s.walls.at(0).friction, e, 1.0};
  const ImpactResult out = run_wall_impact(s);
  record({c.test, c.law, c.material, c.x, "normal restitution", out.v[0][2] / vn, e, 0.005 * e});
  // J along +x turns the ball about -y: R dwy = -5/2 J / m.
  record_tangential(c, imp, s.contact.model == "linear", out.v[0][0] - b.velocity[0], out.w[0][1],
                    b.spin[1], -1.0, r, out.max_overlap);
}

// Balls 0 and 1 (one radius) meeting along x in the xy plane, spins about z. The balls
// move on during the contact, so its normal turns (by about 2 vt t_c / 2R): velocities are
// resolved on the mean normal n of the first and the last step in contact (t = z x n),
// before and after, so that the instantaneous-impact theory applies to second order in that
// angle. The contact points slide at (v0 - v1).t + R (w0z + w1z); the rows are ball 0's.
inline void check_pair_impact(const Case& c, const Scene& s) {
  const BallSettings &b0 = s.balls.at(0), &b1 = s.balls.at(1);
  const double r = b0.radius, e = scene_restitution(s);
  const ImpactResult out = run_pair_impact(s);
  if (out.x_touch.size() < 2 || out.x_release.size() < 2) return;  // run_impact failed
  double nx = 0, ny = 0;
  for (const auto* x : {&out.x_touch, &out.x_release}) {
    const double dx = (*x)[1][0] - (*x)[0][0], dy = (*x)[1][1] - (*x)[0][1];
    const double l = std::hypot(dx, dy);
    nx += dx / l, ny += dy / l;
  }
  const double l = std::hypot(nx, ny);
  nx /= l, ny /= l;
  auto along_n = [&](const auto& a, const auto& b) {
    return (a[0] - b[0]) * nx + (a[1] - b[1]) * ny;
  };
  auto along_t = [&](const auto& a, const auto& b) {
    return -(a[0] - b[0]) * ny + (a[1] - b[1]) * nx;
  };
  const double vn = along_n(b0.velocity, b1.velocity);
  const double s0 = along_t(b0.velocity, b1.velocity) + r * (b0.spin[2] + b1.spin[2]);
  const ObliqueImpact imp{vn, s0, s.material.friction, e, 0.5};
  record({c.test, c.law, c.material, c.x, "normal restitution", -along_n(out.v[0], out.v[1]) / vn,
          e, 0.005 * e});
  const Vec3 zero{0, 0, 0};
  // J along +t on ball 0 at its contact point R n: torque R J about +z.
  record_tangential(c, imp, s.contact.model == "linear",
                    along_t(out.v[0], zero) - along_t(b0.velocity, zero), out.w[0][2], b0.spin[2],
                    1.0, r, out.max_overlap);
}

}  // namespace dem::test
