// Unit quaternions for the orientation of rigid clumps (SPEC 2): q = (w, x, y, z) maps body
// to world coordinates, v_world = q v_body q*.
#pragma once

#include "kernels/vec3.hpp"

namespace dem {

struct Quat {
  Real w, x, y, z;
};

KOKKOS_FORCEINLINE_FUNCTION Quat operator*(Quat a, Quat b) {
  return {
      a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
      a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

KOKKOS_FORCEINLINE_FUNCTION Quat normalised(Quat q) {
  const Real s = Real(1) / dsqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  return {q.w * s, q.x * s, q.y * s, q.z * s};
}

// v' = q v q* for a unit quaternion (Rodrigues form: v + 2 u x (u x v + w v), u = (x, y, z)).
KOKKOS_FORCEINLINE_FUNCTION V3 rotate(Quat q, V3 v) {
  const V3 u{q.x, q.y, q.z};
  const V3 t = cross(u, v) + q.w * v;
  return v + Real(2) * cross(u, t);
}

KOKKOS_FORCEINLINE_FUNCTION V3 rotate_inverse(Quat q, V3 v) {
  return rotate({q.w, -q.x, -q.y, -q.z}, v);
}

// The rotation by angle |a| about a / |a| (a: rotation vector, rad).
KOKKOS_FORCEINLINE_FUNCTION Quat from_rotation_vector(V3 a) {
  const Real angle = norm(a);
  if (!(angle > Real(0))) return {1, 0, 0, 0};
  const Real s = dsin(Real(0.5) * angle) / angle;
  return {dcos(Real(0.5) * angle), s * a.x, s * a.y, s * a.z};
}

// World angular velocity from the world angular momentum L and the principal inverse
// inertia (body axes): omega = R diag(1/I) R^T L.
KOKKOS_FORCEINLINE_FUNCTION V3 angular_velocity(Quat q, V3 L, V3 inv_inertia) {
  const V3 Lb = rotate_inverse(q, L);
  return rotate(q, V3{Lb.x * inv_inertia.x, Lb.y * inv_inertia.y, Lb.z * inv_inertia.z});
}

// Whether a and b are the same number, the sign of a zero included (a NaN never is).
KOKKOS_FORCEINLINE_FUNCTION bool same_value(Real a, Real b) {
  return a == b && (a != Real(0) || Real(1) / a == Real(1) / b);
}

KOKKOS_FORCEINLINE_FUNCTION bool same_value(Quat a, Quat b) {
  return same_value(a.w, b.w) && same_value(a.x, b.x) && same_value(a.y, b.y) &&
         same_value(a.z, b.z);
}

// One step of the orientation with a constant world angular momentum L over dt:
// q(t+dt) = exp(omega_half dt) q(t), omega_half at the mid-step orientation, found by four
// passes of fixed-point iteration (implicit midpoint: time-reversible, so the kinetic energy
// of a torque-free body does not drift). Returns omega_half through `omega`.
// A pass maps the mid-step orientation `half` alone to the next omega, so once `half` repeats
// exactly, every later pass would repeat it too: stopping there gives the four-pass result to
// the bit (tests/analytic/test_clumps.cpp) and saves one to three passes with their sine and
// cosine (at |omega| dt <= 1e-6, `half` mostly repeats at the second or third pass).
KOKKOS_INLINE_FUNCTION Quat advance_orientation(Quat q, V3 L, V3 inv_inertia, Real dt, V3& omega) {
  omega = angular_velocity(q, L, inv_inertia);
  Quat previous{0, 0, 0, 0};  // no unit quaternion
  for (int k = 0; k < 4; ++k) {
    const Quat half = normalised(from_rotation_vector(Real(0.5) * dt * omega) * q);
    if (same_value(half, previous)) break;
    previous = half;
    omega = angular_velocity(half, L, inv_inertia);
  }
  return normalised(from_rotation_vector(dt * omega) * q);
}

}  // namespace dem
