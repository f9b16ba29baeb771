// Bitumen contact laws (SPEC 5.2-5.5) composed from a normal model, a shear model and,
// optionally, contact bonds (SPEC 5.3). Each composition is its own compile-time policy
// with the interface of kernels/contact/linear.hpp, so the kernels' loops are unchanged
// and a law without bonds (or Burgers, or the film factor) has none of their arrays.
//
// Bonded contact: carries tension and does not slip; breaks in tension when the tensile
// normal force reaches phi_n (normal and shear force zeroed, state reset) and in shear when
// |Fs| reaches phi_s (forces of that step kept, Coulomb slip from then on). Unbonded
// contact: no tension (a tensile normal element is relaxed), |Fs| <= mu Fn, with the
// removed-bond friction for contacts whose bond was removed.
#pragma once

#include <string>

#include "kernels/contact/bond.hpp"
#include "kernels/contact/normal_models.hpp"
#include "kernels/contact/shear_models.hpp"

namespace dem {

// The decisions of the law on a lane type (kernels/lane.hpp), shared with the vector kernel
// (kernels/contact/burgers_avx512.hpp). A bond breaks in tension when the tensile normal
// force reaches phi_n, in shear when |Fs| reaches phi_s: compared squared, without the
// square root, so phi_s <= 0 breaks at the first load.
template <class L>
KOKKOS_FORCEINLINE_FUNCTION auto breaks_in_tension(L fn, L phi_n) {
  return fn < L(0) && -fn >= phi_n;
}
template <class L>
KOKKOS_FORCEINLINE_FUNCTION auto breaks_in_shear(L fs2, L phi_s) {
  return phi_s <= L(0) || fs2 >= phi_s * phi_s;
}
// Coulomb slip of an unbonded contact at `limit` = friction x Fn: where |Fs|^2 = fs2 exceeds
// limit^2, the shear force is scaled by limit / |Fs| onto the limit.
template <class L>
KOKKOS_FORCEINLINE_FUNCTION auto slips(L fs2, L limit) {
  return fs2 > limit * limit;
}
template <class L>
KOKKOS_FORCEINLINE_FUNCTION L slip_factor(L fs2, L limit) {
  return limit / lsqrt(fs2);
}

template <class Normal, class Shear, bool Bonds>
struct ComposedLaw {
  static constexpr bool kBonds = Bonds;
  Normal normal;
  Shear shear;
  Real mu = 0;  // Coulomb coefficient of unbonded and broken contacts
  BondParams bonds;

  struct History {
    typename Normal::History n;
    typename Shear::History s;
    BondHistory b;  // empty without bonds
    // Every per-contact array by name; names are prefixed by their part of the law.
    template <class F>
    void each(F&& f) const {
      n.each(
          [&](const char* name, const auto& v) { f((std::string("normal/") + name).c_str(), v); });
      s.each(
          [&](const char* name, const auto& v) { f((std::string("shear/") + name).c_str(), v); });
      if constexpr (Bonds) b.each(f);
    }
  };

  // per_bond_strengths: hold phi_n and phi_s per pair (allocate_history, contact_set.hpp).
  static History allocate(int cap, bool per_bond_strengths = true) {
    History h{Normal::allocate(cap), Shear::allocate(cap), {}};
    if constexpr (Bonds) h.b = allocate_bonds(cap, per_bond_strengths);
    return h;
  }
  KOKKOS_INLINE_FUNCTION static void reset(const History& h, int k) {
    release(h, k);
    if constexpr (Bonds) {
      h.b.state(k) = kUnbonded;
      if (h.b.stores_strengths()) h.b.phi_n(k) = h.b.phi_s(k) = 0;
    }
  }
  // Contact lost: mechanical state cleared, the bond state (broken, removed) kept.
  KOKKOS_INLINE_FUNCTION static void release(const History& h, int k) {
    Normal::reset(h.n, k);
    Shear::reset(h.s, k);
  }
  // a and b of the same layout (both hold the bond strengths, or neither).
  KOKKOS_INLINE_FUNCTION static void copy(const History& a, int i, const History& b, int j) {
    Normal::copy(a.n, i, b.n, j);
    Shear::copy(a.s, i, b.s, j);
    if constexpr (Bonds) {
      b.b.state(j) = a.b.state(i);
      if (b.b.stores_strengths()) {
        b.b.phi_n(j) = a.b.phi_n(i);
        b.b.phi_s(j) = a.b.phi_s(i);
      }
    }
  }
  void prepare(Real dt) {
    normal.prepare(dt);
    shear.prepare(dt);
  }

  KOKKOS_INLINE_FUNCTION int bond_state(const History& h, int k) const {
    if constexpr (Bonds)
      return h.b.state(k);
    else
      return kUnbonded;
  }
  KOKKOS_INLINE_FUNCTION bool engaged(const History& h, int k, Real overlap) const {
    return overlap > 0 || bond_state(h, k) == kBonded;
  }
  KOKKOS_INLINE_FUNCTION bool uses_mass() const { return false; }

  KOKKOS_FORCEINLINE_FUNCTION V3 force(const History& h, int k, const ContactGeometry& g,
                                       Real dt) const {
    int state = bond_state(h, k);
    if constexpr (Bonds) {
      if (state == kUnbonded && bonds.bond_new_contacts && g.overlap > 0) {
        make_bond(bonds.strength, h.b, k, g.gi, g.gj);
        state = kBonded;
      }
    }
    const V3 n = g.n;
    const V3 vs = g.vrel - dot(g.vrel, n) * n;
    Real fn = normal.update(h.n, k, g.overlap, dt);
    V3 fs = state == kBonded ? shear.update(h.s, k, g, vs, dt)
                             : shear.update_unbonded(h.s, k, g, vs, dt);
    if constexpr (Bonds) {
      if (state == kBonded) {
        // fn < 0 first: the strength (a per-bond array when drawn) is read only in tension.
        if (fn < 0 && breaks_in_tension(fn, h.b.normal_strength(k, bonds.strength))) {
          h.b.state(k) = kBroken;
          record_break(bonds, g.gi, g.gj, g.point.x, g.point.y, g.point.z, kTensileBreak);
          release(h, k);
          return V3{0, 0, 0};
        }
        if (breaks_in_shear(norm2(fs), h.b.shear_strength(k, bonds.strength))) {
          h.b.state(k) = kBroken;
          record_break(bonds, g.gi, g.gj, g.point.x, g.point.y, g.point.z, kShearBreak);
        }
        return fn * n + fs;
      }
    }
    if (fn < 0) {
      Normal::relax(h.n, k);
      fn = 0;
    }
    const Real friction = state == kRemoved ? bonds.removed_friction : mu;
    const Real limit = friction * fn;
    const Real ft2 = norm2(fs);
    if (slips(ft2, limit)) {
      const Real s = slip_factor(ft2, limit);
      Shear::scale(h.s, k, s);
      fs = s * fs;
    }
    return fn * n + fs;
  }

  KOKKOS_INLINE_FUNCTION static V3 shear_force(const History& h, int k) {
    return Shear::force(h.s, k);
  }
  KOKKOS_INLINE_FUNCTION Real normal_stiffness() const { return normal.stiffness(); }
  KOKKOS_INLINE_FUNCTION Real shear_stiffness() const { return shear.stiffness(); }
  KOKKOS_INLINE_FUNCTION Real normal_stiffness(const History& h, int k) const {
    return normal.stiffness(h.n, k);
  }
  KOKKOS_INLINE_FUNCTION Real shear_stiffness(const History&, int) const {
    return shear.stiffness();
  }
  KOKKOS_INLINE_FUNCTION Real stored_energy(const History& h, int k, Real overlap) const {
    if (!engaged(h, k, overlap)) return 0;
    return normal.energy(h.n, k, overlap) +
           (bond_state(h, k) == kBonded ? shear.energy(h.s, k) : shear.energy_unbonded(h.s, k));
  }
};

}  // namespace dem
