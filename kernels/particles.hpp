// Structure-of-arrays ball storage (ARCHITECTURE.md, Storage). Arrays are indexed by ball
// index; `gid` holds the global id that contacts are keyed by.
#pragma once

#include <cstddef>
#include <string>

#include "kernels/types.hpp"

namespace dem {

inline constexpr int kFixedBody = -2;

struct ParticleViews {
  int n = 0;
  Kokkos::View<int*, MemSpace> gid;
  Vec3View x;        // m, position (whole steps)
  Vec3View v;        // m/s, velocity (half steps)
  Vec3View w;        // rad/s, angular velocity (half steps)
  Vec3View f;        // N, net force of the last step (before damping)
  Vec3View m;        // N m, net moment of the last step (before damping)
  Vec3View x_ref;    // m, position at the last neighbour-list build
  RealView radius;   // m
  RealView mass;     // kg (density scaling applied)
  RealView inertia;  // kg m^2, 2/5 m R^2 for a sphere
  IntView body;      // clump of the ball (kernels/clump_motion.hpp), -1 for a free ball,
                     // kFixedBody for a ball that never moves (docs/ball-files.md)

  void allocate(int count) {
    n = count;
    gid = Kokkos::View<int*, MemSpace>("gid", count);
    x = Vec3View("x", count);
    v = Vec3View("v", count);
    w = Vec3View("w", count);
    f = Vec3View("f", count);
    m = Vec3View("m", count);
    x_ref = Vec3View("x_ref", count);
    radius = RealView("radius", count);
    mass = RealView("mass", count);
    inertia = RealView("inertia", count);
    body = IntView("body", count);
    Kokkos::deep_copy(body, -1);
  }
  // Bytes of the per-ball arrays above.
  std::size_t bytes() const {
    return gid.span() * sizeof(int) + body.span() * sizeof(int) +
           (x.span() + v.span() + w.span() + f.span() + m.span() + x_ref.span() + radius.span() +
            mass.span() + inertia.span()) *
               sizeof(Real);
  }
};

}  // namespace dem
