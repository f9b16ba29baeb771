// Simulation box: periodic axes use the minimum-image convention; non-periodic axes are
// unbounded (walls confine the balls there).
#pragma once

#include "kernels/vec3.hpp"

namespace dem {

struct Box {
  Real lo[3] = {0, 0, 0};
  Real len[3] = {0, 0, 0};
  int periodic[3] = {0, 0, 0};

  // Positions are kept inside the box, so |d| < len and one shift suffices (no floor: it
  // is a library call without SSE4.1).
  KOKKOS_FORCEINLINE_FUNCTION Real image(int axis, Real d) const {
    if (!periodic[axis]) return d;
    const Real half = Real(0.5) * len[axis];
    if (d > half) return d - len[axis];
    if (d < -half) return d + len[axis];
    return d;
  }
  // Separation b - a under the minimum-image convention.
  KOKKOS_FORCEINLINE_FUNCTION V3 delta(V3 a, V3 b) const {
    return {image(0, b.x - a.x), image(1, b.y - a.y), image(2, b.z - a.z)};
  }
  // Brings a position that moved less than one box length back into the box.
  KOKKOS_FORCEINLINE_FUNCTION Real wrap(int axis, Real x) const {
    if (!periodic[axis]) return x;
    if (x >= lo[axis] + len[axis]) return x - len[axis];
    if (x < lo[axis]) return x + len[axis];
    return x;
  }
  // Any position into the box (host set-up of arbitrary input).
  KOKKOS_INLINE_FUNCTION Real wrap_far(int axis, Real x) const {
    if (!periodic[axis]) return x;
    Real s = x - lo[axis];
    s -= len[axis] * dfloor(s / len[axis]);
    return lo[axis] + (s < len[axis] ? s : Real(0));
  }
  KOKKOS_INLINE_FUNCTION bool any_periodic() const {
    return periodic[0] || periodic[1] || periodic[2];
  }
};

}  // namespace dem
