// Kinematics of one contact as the contact laws see it: the unit normal from the first
// entity to the second, the overlap, lever arms and the relative velocity of the second
// entity's contact point with respect to the first's (SPEC 5.1).
#pragma once

#include "kernels/vec3.hpp"

namespace dem {

struct ContactGeometry {
  V3 n;             // unit normal, first -> second
  Real overlap;     // m, U > 0 when touching, < 0 for a gap
  Real li, lj;      // m, centre-to-contact-point distances
  V3 vrel;          // m/s, v_second - v_first at the contact point (rotations included)
  V3 spin;          // rad/s, mean angular velocity (rotates the shear force about n)
  Real m_eff;       // kg, reduced mass (viscous dashpots)
  V3 point;         // m, contact point x_first + l_i n (break records)
  GlobalId gi, gj;  // global ids of the two balls (per-bond random draws, break records)
};

// v_rel = v_j - v_i - (l_i w_i + l_j w_j) x n  for contact point x_c = x_i + l_i n.
KOKKOS_FORCEINLINE_FUNCTION V3 contact_point_velocity(V3 vi, V3 wi, Real li, V3 vj, V3 wj, Real lj,
                                                      V3 n) {
  return vj - vi - cross(li * wi + lj * wj, n);
}

// Carries a vector stored in last step's contact plane into the current one: project it
// onto the plane of n, rotate it about n by the pair's mean spin over dt, and restore its
// magnitude (a rigid rotation of the pair must not change |v|).
KOKKOS_FORCEINLINE_FUNCTION V3 rotate_into_plane(V3 v, V3 n, V3 spin, Real dt) {
  const Real before = norm2(v);
  if (before > 0) {
    v = v - dot(v, n) * n;
    v = v + (dot(spin, n) * dt) * cross(n, v);
    const Real after = norm2(v);
    if (after > 0) v = dsqrt(before / after) * v;
  }
  return v;
}

}  // namespace dem
