// Kinematics of one contact as the contact laws see it: the unit normal from the first
// entity to the second, the overlap, lever arms and the relative velocity of the second
// entity's contact point with respect to the first's (SPEC 5.1).
#pragma once

#include "kernels/vec3.hpp"

namespace dem {

struct ContactGeometry {
  V3 n;          // unit normal, first -> second
  Real overlap;  // m, U > 0 when touching
  Real li, lj;   // m, centre-to-contact-point distances
  V3 vrel;       // m/s, v_second - v_first at the contact point (rotations included)
  V3 spin;       // rad/s, mean angular velocity (rotates the shear force about n)
  Real m_eff;    // kg, reduced mass (viscous dashpots)
};

// v_rel = v_j - v_i - (l_i w_i + l_j w_j) x n  for contact point x_c = x_i + l_i n.
KOKKOS_FORCEINLINE_FUNCTION V3 contact_point_velocity(V3 vi, V3 wi, Real li, V3 vj, V3 wj, Real lj,
                                                      V3 n) {
  return vj - vi - cross(li * wi + lj * wj, n);
}

}  // namespace dem
