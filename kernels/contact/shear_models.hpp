// Shear-direction models of the composed bitumen laws (kernels/contact/composed_law.hpp).
// Each advances its state with the shear part vs of the relative contact velocity and
// returns the shear force on the second entity; the state vectors live in the contact plane
// and are carried into the current plane every step (rotate_into_plane).
//   LinearShear   SPEC 5.1: dFs = -Ks vs dt.
//   BurgersShear  SPEC 5.4: one Burgers element per component for the shear displacement
//                 u_s (du_s = vs dt), force -f. The update is linear with scalar
//                 coefficients, so applying it per global component is frame-invariant.
#pragma once

#include "kernels/contact/burgers.hpp"
#include "kernels/contact/geometry.hpp"

namespace dem {

struct LinearShear {
  Real ks = 0;  // N/m

  struct History {
    Vec3View f;  // N, elastic shear force on the second entity
    template <class F>
    void each(F&& visit) const {
      visit("f", f);
    }
  };
  static History allocate(int cap) { return {Vec3View("shear_f", cap)}; }
  KOKKOS_INLINE_FUNCTION static void reset(const History& h, int k) { store3(h.f, k, V3{0, 0, 0}); }
  KOKKOS_INLINE_FUNCTION static void copy(const History& a, int i, const History& b, int j) {
    store3(b.f, j, load3(a.f, i));
  }
  void prepare(Real) {}

  KOKKOS_FORCEINLINE_FUNCTION V3 update(const History& h, int k, const ContactGeometry& g, V3 vs,
                                        Real dt) const {
    const V3 fs = rotate_into_plane(load3(h.f, k), g.n, g.spin, dt) - (ks * dt) * vs;
    store3(h.f, k, fs);
    return fs;
  }
  KOKKOS_FORCEINLINE_FUNCTION V3 update_unbonded(const History& h, int k, const ContactGeometry& g,
                                                 V3 vs, Real dt) const {
    return update(h, k, g, vs, dt);
  }
  KOKKOS_INLINE_FUNCTION Real energy_unbonded(const History& h, int k) const {
    return energy(h, k);
  }
  // Coulomb slip: the stored force is scaled onto the limit.
  KOKKOS_INLINE_FUNCTION static void scale(const History& h, int k, Real s) {
    store3(h.f, k, s * load3(h.f, k));
  }
  KOKKOS_INLINE_FUNCTION static V3 force(const History& h, int k) { return load3(h.f, k); }
  KOKKOS_INLINE_FUNCTION Real stiffness() const { return ks; }
  KOKKOS_INLINE_FUNCTION Real energy(const History& h, int k) const {
    return ks > 0 ? Real(0.5) * norm2(load3(h.f, k)) / ks : Real(0);
  }
};

// The linear shear spring of a contact without an intact bond under
// bonds.unbonded_shear = "frictional" (SPEC 11): dFs = -Ks vs dt on the force carried into
// the current plane. On lanes: V3 with Real, or simd::W3 with D8 (the AVX-512 kernel).
template <class V, class L>
KOKKOS_FORCEINLINE_FUNCTION V frictional_spring(V f_in_plane, V vs, L ks_dt) {
  return f_in_plane - ks_dt * vs;
}

struct BurgersShear {
  BurgersParams params;
  BurgersStep step;  // coefficients for dt, set by prepare()

  struct History {
    Vec3View f;   // N, shear force on the second entity
    Vec3View uk;  // m, Kelvin displacement (of the second relative to the first, negated)
    template <class F>
    void each(F&& visit) const {
      visit("f", f);
      visit("uk", uk);
    }
  };
  static History allocate(int cap) {
    return {Vec3View("burgers_s_f", cap), Vec3View("burgers_s_uk", cap)};
  }
  KOKKOS_INLINE_FUNCTION static void reset(const History& h, int k) {
    store3(h.f, k, V3{0, 0, 0});
    store3(h.uk, k, V3{0, 0, 0});
  }
  KOKKOS_INLINE_FUNCTION static void copy(const History& a, int i, const History& b, int j) {
    store3(b.f, j, load3(a.f, i));
    store3(b.uk, j, load3(a.uk, i));
  }
  void prepare(Real dt) { step = burgers_step_coefficients(params, dt); }

  // > 0: a contact without an intact bond takes a linear spring of this stiffness (N/m) in
  // shear instead of the Burgers element (bonds.unbonded_shear = "frictional", SPEC 11); its
  // Kelvin displacement is left as it was (such a pair never bonds again, or had none).
  Real frictional_ks = 0;

  // The element sees the displacement -u_s, so its force is the force on the second entity.
  KOKKOS_FORCEINLINE_FUNCTION V3 update(const History& h, int k, const ContactGeometry& g, V3 vs,
                                        Real dt) const {
    V3 f = rotate_into_plane(load3(h.f, k), g.n, g.spin, dt);
    V3 uk = rotate_into_plane(load3(h.uk, k), g.n, g.spin, dt);
    const V3 du = -dt * vs;
    burgers_advance(step, du.x, f.x, uk.x);
    burgers_advance(step, du.y, f.y, uk.y);
    burgers_advance(step, du.z, f.z, uk.z);
    store3(h.f, k, f);
    store3(h.uk, k, uk);
    return f;
  }
  // Shear of a contact without an intact bond (ComposedLaw::force).
  KOKKOS_FORCEINLINE_FUNCTION V3 update_unbonded(const History& h, int k, const ContactGeometry& g,
                                                 V3 vs, Real dt) const {
    if (frictional_ks <= 0) return update(h, k, g, vs, dt);
    const V3 f = frictional_spring(rotate_into_plane(load3(h.f, k), g.n, g.spin, dt), vs,
                                   frictional_ks * dt);
    store3(h.f, k, f);
    return f;
  }
  KOKKOS_INLINE_FUNCTION Real energy_unbonded(const History& h, int k) const {
    return frictional_ks > 0 ? Real(0.5) * norm2(load3(h.f, k)) / frictional_ks : energy(h, k);
  }
  // Coulomb slip: the force is scaled onto the limit; the Kelvin displacement is kept (the
  // slip is taken by a frictional slider in series and is not recovered).
  KOKKOS_INLINE_FUNCTION static void scale(const History& h, int k, Real s) {
    store3(h.f, k, s * load3(h.f, k));
  }
  KOKKOS_INLINE_FUNCTION static V3 force(const History& h, int k) { return load3(h.f, k); }
  KOKKOS_INLINE_FUNCTION Real stiffness() const { return params.km; }
  KOKKOS_INLINE_FUNCTION Real energy(const History& h, int k) const {
    const V3 f = load3(h.f, k), uk = load3(h.uk, k);
    return Real(0.5) * norm2(f) / params.km + Real(0.5) * params.kk * norm2(uk);
  }
};

}  // namespace dem
