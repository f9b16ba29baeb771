// Linear contact law (SPEC 5.1): secant normal force Fn = Kn U, incremental shear force
// dFs = -Ks Vs dt kept in the current contact plane, Coulomb slip |Fs| <= mu |Fn|.
// Optional viscous dashpots (fraction of critical damping) reproduce the LAMMPS
// gran/hooke/history peer scene; they are zero in the study's scenes.
//
// Contact-law policy interface (every law provides the same members, so the kernels' loops
// in kernels/contact/pair_forces.hpp and kernels/integrate.hpp are written once; the
// bitumen laws of kernels/contact/composed_law.hpp follow it too):
//   struct History                      per-contact state arrays (sized to capacity)
//   History allocate(int capacity)      allocation, zero state
//   reset(h, k)                         state of a pair new to the neighbour list
//   release(h, k)                       contact lost: mechanical state cleared (bond memory kept)
//   copy(from, a, to, b)                state carried over at a rebuild
//   prepare(dt)                         host: loop-invariant coefficients for this step
//   bool engaged(h, k, U)               whether the pair exerts force (touching, or bonded)
//   V3 force(h, k, g, dt)               force on the second entity; updates history k
//   V3 shear_force(h, k)                stored shear force on the second entity
//   int bond_state(h, k)                BondState (kernels/contact/bond.hpp)
//   Real stored_energy(h, k, U)         elastic energy held by the contact
//   Real normal_stiffness(h, k), shear_stiffness(h, k)   instantaneous stiffness (SPEC 4)
#pragma once

#include "kernels/contact/bond.hpp"
#include "kernels/contact/coulomb_slip.hpp"
#include "kernels/contact/geometry.hpp"

namespace dem {

struct LinearLaw {
  static constexpr bool kBonds = false;
  Real kn = 0;      // N/m, contact normal stiffness
  Real ks = 0;      // N/m, contact shear stiffness
  Real mu = 0;      // Coulomb friction coefficient
  Real zeta_n = 0;  // normal dashpot, fraction of critical
  Real zeta_s = 0;  // shear dashpot, fraction of critical

  struct History {
    Vec3View shear;  // N, elastic shear force on the second entity
    // Every per-contact array by name (checkpoints, src/engine/contact_arrays.hpp).
    template <class F>
    void each(F&& f) const {
      f("shear", shear);
    }
  };

  static History allocate(int capacity) { return {Vec3View("linear_shear", capacity)}; }

  KOKKOS_INLINE_FUNCTION static void reset(const History& h, int k) {
    h.shear(k, 0) = h.shear(k, 1) = h.shear(k, 2) = 0;
  }
  KOKKOS_INLINE_FUNCTION static void release(const History& h, int k) { reset(h, k); }
  KOKKOS_INLINE_FUNCTION static void copy(const History& from, int a, const History& to, int b) {
    to.shear(b, 0) = from.shear(a, 0);
    to.shear(b, 1) = from.shear(a, 1);
    to.shear(b, 2) = from.shear(a, 2);
  }
  KOKKOS_INLINE_FUNCTION bool engaged(const History&, int, Real overlap) const {
    return overlap > 0;
  }
  KOKKOS_INLINE_FUNCTION bool uses_mass() const { return zeta_n > 0 || zeta_s > 0; }
  void prepare(Real) {}
  KOKKOS_INLINE_FUNCTION int bond_state(const History&, int) const { return kUnbonded; }
  KOKKOS_INLINE_FUNCTION static V3 shear_force(const History& h, int k) {
    return load3(h.shear, k);
  }
  KOKKOS_INLINE_FUNCTION Real normal_stiffness() const { return kn; }
  KOKKOS_INLINE_FUNCTION Real shear_stiffness() const { return ks; }
  KOKKOS_INLINE_FUNCTION Real normal_stiffness(const History&, int) const { return kn; }
  KOKKOS_INLINE_FUNCTION Real shear_stiffness(const History&, int) const { return ks; }

  KOKKOS_FORCEINLINE_FUNCTION V3 force(const History& h, int k, const ContactGeometry& g,
                                       Real dt) const {
    const V3 n = g.n;
    V3 fs = rotate_into_plane(load3(h.shear, k), n, g.spin, dt);
    const Real vn = dot(g.vrel, n);
    const V3 vs = g.vrel - vn * n;
    fs = fs - (ks * dt) * vs;

    Real fn = kn * g.overlap;  // repulsive, on the second entity along +n
    V3 fs_total = fs;
    if (uses_mass()) {
      // Dashpot coefficients 2 zeta sqrt(m_eff K); sqrt(K) is loop invariant.
      const Real root_m = dsqrt(g.m_eff);
      const Real cn = (2 * zeta_n * dsqrt(kn)) * root_m;
      fn -= cn * normal_velocity_now(vn, fn, cn, dt, g.m_eff);
      if (ks > 0) fs_total = fs - ((2 * zeta_s * dsqrt(ks)) * root_m) * vs;
    }

    if (coulomb_slip(mu * dabs(fn), fs, fs_total) && zeta_s <= 0) fs = fs_total;
    store3(h.shear, k, fs);
    return fn * n + fs_total;
  }

  // The normal dashpot needs vn(t); the kernels hold vn(t - dt/2) (issue 33.5: using it makes
  // the damping first order in dt, 3 % too strong at t_c/50 for zeta = 0.5). Over the half
  // step this contact alone changes vn by (dt/2) fn(t)/m_eff with fn(t) = Kn U - cn vn(t):
  //   vn(t) = (vn(t - dt/2) + h Kn U) / (1 + h cn),  h = dt / (2 m_eff),
  // the trapezoidal (second-order) damping of an isolated contact. In a ball with several
  // contacts the others' forces are left out of the half step (first order in them).
  // The shear dashpot keeps vs(t - dt/2) (first order).
  KOKKOS_FORCEINLINE_FUNCTION static Real normal_velocity_now(Real vn, Real elastic, Real cn,
                                                              Real dt, Real m_eff) {
    const Real h = (Real(0.5) * dt) / m_eff;
    return (vn + h * elastic) / (Real(1) + h * cn);
  }

  KOKKOS_INLINE_FUNCTION Real stored_energy(const History& h, int k, Real overlap) const {
    Real e = overlap > 0 ? Real(0.5) * kn * overlap * overlap : Real(0);
    if (ks > 0) e += Real(0.5) * norm2(load3(h.shear, k)) / ks;
    return e;
  }
};

}  // namespace dem
