// Rigid walls (SPEC 2, 6): a finite planar platen (a thin disc) and an inward-facing cylinder
// with its axis along z. The ball-wall normal is the shortest line from the ball centre to
// the wall; the wall plays the "second entity" of the contact law, so the law's force is
// the force on the wall and the ball receives its opposite.
#pragma once

#include <limits>

#include "kernels/contact/geometry.hpp"

namespace dem {

inline constexpr int kMaxWalls = 8;

enum WallType : int { kPlaten = 0, kCylinder = 1 };

struct WallParams {
  int type = kPlaten;
  int active = 0;
  Real p[3] = {0, 0, 0};    // platen centre; a point on the cylinder axis (its lower end)
  Real n[3] = {0, 0, 1};    // platen unit normal, pointing into the sample
  Real radius = 0;          // m, platen disc radius / cylinder radius
  Real height = 0;          // m, cylinder length above p (0: unbounded)
  Real vel[3] = {0, 0, 0};  // m/s, platen translation velocity
  Real radial_vel = 0;      // m/s, cylinder radius rate
};

struct WallSet {
  int count = 0;
  WallParams wall[kMaxWalls];
};

struct WallContact {
  bool touching;
  V3 n;          // unit normal, ball centre -> wall
  Real overlap;  // m
  V3 wall_velocity;
};

KOKKOS_FORCEINLINE_FUNCTION WallContact wall_contact(const WallParams& w, V3 x, Real r) {
  WallContact c{false, {0, 0, 0}, 0, {w.vel[0], w.vel[1], w.vel[2]}};
  if (!w.active) return c;
  if (w.type == kPlaten) {
    const V3 nw{w.n[0], w.n[1], w.n[2]};
    const V3 rel = x - V3{w.p[0], w.p[1], w.p[2]};
    const Real d = dot(rel, nw);  // signed distance in front of the platen
    const V3 radial = rel - d * nw;
    const Real rho = norm(radial);
    // A thin disc, touched from either face or at its rim: the distance to it is continuous,
    // so is the force. (A one-sided platen would meet a ball that went round its rim as it
    // moved back under it with an overlap of its whole radius, and shoot it off.)
    if (rho <= w.radius) {
      c.n = d >= 0 ? -nw : nw;
      c.overlap = r - (d >= 0 ? d : -d);
    } else {
      const V3 rim = (w.radius / rho) * radial - rel;  // ball centre -> nearest rim point
      const Real dist = norm(rim);
      if (dist <= 0) return c;
      c.n = (Real(1) / dist) * rim;
      c.overlap = r - dist;
    }
  } else {
    const Real dz = x.z - w.p[2];
    if (w.height > 0 && (dz < 0 || dz > w.height)) return c;
    const V3 radial{x.x - w.p[0], x.y - w.p[1], 0};
    const Real rho = norm(radial);
    if (rho <= 0) return c;
    c.n = (Real(1) / rho) * radial;
    c.overlap = rho + r - w.radius;
    c.wall_velocity = w.radial_vel * c.n;
  }
  c.touching = c.overlap > 0;
  return c;
}

// Whether ball (x, r) may touch wall w: false only where wall_contact() finds no contact for
// certain, without its square roots (the per-step wall loop of kernels/integrate.hpp, where
// most balls are far from every wall). The margin, 1024 x the epsilon of Real (2.3e-13 in
// double, 1.2e-4 in float) of the lengths involved, exceeds the rounding of wall_contact's
// distances (a few epsilon of them) a hundred times, so the two never disagree on a contact
// and no result changes (tests/analytic/test_walls.cpp). Platen: the distance to the disc
// is at least the distance |d| to its plane (the same d as wall_contact); a ball within r of
// the disc is within R + 2r of its centre, which bounds the rounding of the rim distance.
// Cylinder: the overlap rho + r - R is positive only where rho^2 >= (R - r)^2; a ball wider
// than a tenth of the cylinder (r > R / 10: R - r would carry too much rounding) always takes
// the full test.
inline constexpr Real kWallMargin = 1024 * std::numeric_limits<Real>::epsilon();

KOKKOS_FORCEINLINE_FUNCTION bool wall_may_touch(const WallParams& w, V3 x, Real r) {
  if (!w.active) return false;
  if (w.type == kPlaten) {
    const Real d = dot(x - V3{w.p[0], w.p[1], w.p[2]}, V3{w.n[0], w.n[1], w.n[2]});
    return dabs(d) < r + kWallMargin * (r + w.radius);
  }
  const Real dz = x.z - w.p[2];
  if (w.height > 0 && (dz < 0 || dz > w.height)) return false;
  const Real gap = w.radius - r;
  if (!(gap > Real(0.9) * w.radius)) return true;
  const Real rx = x.x - w.p[0], ry = x.y - w.p[1];
  return rx * rx + ry * ry >= gap * gap * (Real(1) - kWallMargin);
}

}  // namespace dem
