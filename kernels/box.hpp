// Simulation box: periodic axes use the minimum-image convention; non-periodic axes are
// unbounded (walls confine the balls there).
#pragma once

#include "kernels/vec3.hpp"

namespace dem {

struct Box {
  Real lo[3] = {0, 0, 0};
  Real len[3] = {0, 0, 0};
  int periodic[3] = {0, 0, 0};

  KOKKOS_INLINE_FUNCTION Real image(int axis, Real d) const {
    if (!periodic[axis]) return d;
    return d - len[axis] * dfloor(d / len[axis] + Real(0.5));
  }
  // Separation b - a under the minimum-image convention.
  KOKKOS_INLINE_FUNCTION V3 delta(V3 a, V3 b) const {
    return {image(0, b.x - a.x), image(1, b.y - a.y), image(2, b.z - a.z)};
  }
  KOKKOS_INLINE_FUNCTION Real wrap(int axis, Real x) const {
    if (!periodic[axis]) return x;
    Real s = x - lo[axis];
    s -= len[axis] * dfloor(s / len[axis]);
    return lo[axis] + s;
  }
  KOKKOS_INLINE_FUNCTION bool any_periodic() const {
    return periodic[0] || periodic[1] || periodic[2];
  }
};

}  // namespace dem
