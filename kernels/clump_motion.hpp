// Rigid clumps (SPEC 2): bodies made of member balls. Each step the members' contact forces
// and moments (computed like any ball's, members of one clump never touch each other) are
// summed into the clump's force F and moment M about its centre of mass; the clump moves
// by the centred-difference scheme of SPEC 3 with local damping,
//   V(t+dt/2) = V(t-dt/2) + damp(F + M_c g) dt / M_c,   X(t+dt) = X(t) + V dt,
//   L(t+dt/2) = L(t-dt/2) + damp(M) dt,                  q(t+dt) = exp(omega dt) q(t),
// with the world angular momentum L and the orientation q (kernels/quaternion.hpp); the
// members are then placed rigidly: x_i = X + q b_i, v_i = V + omega x (x_i - X), w_i = omega.
#pragma once

#include "kernels/box.hpp"
#include "kernels/particles.hpp"
#include "kernels/quaternion.hpp"

namespace dem {

using QuatView = Kokkos::View<Real* [4], Kokkos::LayoutRight, MemSpace>;

struct ClumpViews {
  int n = 0;
  Vec3View x;            // m, centre of mass (whole steps)
  Vec3View v;            // m/s (half steps)
  Vec3View L;            // kg m^2/s, world angular momentum (half steps)
  Vec3View w;            // rad/s, world angular velocity of the last step (half steps)
  QuatView q;            // body -> world orientation (whole steps)
  Vec3View inv_inertia;  // 1/(kg m^2), principal, body axes
  RealView mass;         // kg
  Vec3View f;            // N, net force of the last step (before damping, with gravity)
  Vec3View m;            // N m, net moment about the centre of the last step
  IntView offset;        // CSR of the members, size n + 1
  IntView member;        // ball index of each member
  Vec3View body_offset;  // m, member centre in body axes

  void allocate(int count, int members) {
    n = count;
    x = Vec3View("clump_x", count);
    v = Vec3View("clump_v", count);
    L = Vec3View("clump_L", count);
    w = Vec3View("clump_w", count);
    q = QuatView("clump_q", count);
    inv_inertia = Vec3View("clump_inv_inertia", count);
    mass = RealView("clump_mass", count);
    f = Vec3View("clump_f", count);
    m = Vec3View("clump_m", count);
    offset = IntView("clump_offset", count + 1);
    member = IntView("clump_member", members);
    body_offset = Vec3View("clump_body_offset", members);
  }
};

KOKKOS_INLINE_FUNCTION Quat load_quat(const QuatView& q, int c) {
  return {q(c, 0), q(c, 1), q(c, 2), q(c, 3)};
}

struct ClumpMotion {
  Real dt = 0;
  Real gravity[3] = {0, 0, 0};
  Real alpha = 0;  // local damping
};

// Local damping of a clump's force or moment: each component reduced by alpha |f_c| sign(v_c).
KOKKOS_INLINE_FUNCTION V3 damped(V3 f, V3 v, Real alpha) {
  return V3{f.x - alpha * dabs(f.x) * dsign(v.x), f.y - alpha * dabs(f.y) * dsign(v.y),
            f.z - alpha * dabs(f.z) * dsign(v.z)};
}

// Returns the largest squared member displacement since the last neighbour build.
template <class Exec>
double move_clumps(const Exec& exec, const ClumpViews& c, const ParticleViews& p, const Box& box,
                   const ClumpMotion& mp) {
  double max_disp2 = 0;
  if (c.n == 0) return max_disp2;
  Kokkos::parallel_reduce(
      "move_clumps", Kokkos::RangePolicy<Exec>(exec, 0, c.n),
      KOKKOS_LAMBDA(const int k, double& disp2) {
        const V3 X = load3(c.x, k);
        const Real mass = c.mass(k);
        V3 F = mass * V3{mp.gravity[0], mp.gravity[1], mp.gravity[2]}, M{0, 0, 0};
        for (int s = c.offset(k); s < c.offset(k + 1); ++s) {  // member order: deterministic
          const int b = c.member(s);
          const V3 fb = load3(p.f, b);
          F = F + fb;
          M = M + load3(p.m, b) + cross(box.delta(X, load3(p.x, b)), fb);
        }
        store3(c.f, k, F);
        store3(c.m, k, M);
        V3 V = load3(c.v, k);
        V = V + (mp.dt / mass) * damped(F, V, mp.alpha);
        const V3 L = load3(c.L, k) + mp.dt * damped(M, load3(c.w, k), mp.alpha);
        V3 omega;
        const Quat q =
            advance_orientation(load_quat(c.q, k), L, load3(c.inv_inertia, k), mp.dt, omega);
        V3 Xn = X + mp.dt * V;
        Xn = V3{box.wrap(0, Xn.x), box.wrap(1, Xn.y), box.wrap(2, Xn.z)};
        store3(c.x, k, Xn);
        store3(c.v, k, V);
        store3(c.L, k, L);
        store3(c.w, k, omega);
        c.q(k, 0) = q.w, c.q(k, 1) = q.x, c.q(k, 2) = q.y, c.q(k, 3) = q.z;
        for (int s = c.offset(k); s < c.offset(k + 1); ++s) {
          const int b = c.member(s);
          const V3 r = rotate(q, load3(c.body_offset, s));
          const V3 xb = Xn + r;
          store3(p.x, b, V3{box.wrap(0, xb.x), box.wrap(1, xb.y), box.wrap(2, xb.z)});
          store3(p.v, b, V + cross(omega, r));
          store3(p.w, b, omega);
          const double d2 = norm2(box.delta(load3(p.x_ref, b), xb));
          if (d2 > disp2) disp2 = d2;
        }
      },
      Kokkos::Max<double>(max_disp2));
  return max_disp2;
}

}  // namespace dem
