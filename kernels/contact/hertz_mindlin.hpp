// Hertz-Mindlin contact law (docs/contact-hertz-mindlin.md), the policy interface of
// kernels/contact/linear.hpp. With U the overlap, R* = Ri Rj / (Ri + Rj) (R* = Ri at a
// wall), a = sqrt(R* U):
//   normal      Fn = 4/3 E* sqrt(R*) U^(3/2)           (Hertz; Johnson 1985, Eq. 4.23)
//               Sn = dFn/dU = 2 E* a
//   tangential  dFs = -St Vs dt, St = 8 G* a            (Mindlin no-slip, incremental, kept
//               in the current contact plane as in the linear law), |Fs| <= mu |Fn|
//   damping     Fn,d = -2 sqrt(5/6) beta sqrt(Sn m*) Vn, Fs,d = -2 sqrt(5/6) beta sqrt(St m*) Vs
//               (Tsuji, Tanaka & Ishida, Powder Technol. 71, 1992, in the form of LIGGGHTS
//               pair gran model hertz), beta < 0 from the restitution e by
//               src/protocol/hertz_restitution.hpp (host set-up, 0 for e = 1).
//   no pull     Fn + Fn,d >= 0: the dashpot does not pull the surfaces together at
//               separation (LIGGGHTS limitForce), so friction never acts on a pull and a
//               contact that slides throughout takes the tangential impulse mu x the normal
//               one (Chung & Ooi 2011, tests 4-8).
// E* and G* are the pair's effective moduli (1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2,
// 1/G* = 2(2-nu1)(1+nu1)/E1 + 2(2-nu2)(1+nu2)/E2), set on the host (src/protocol/scene_setup).
#pragma once

#include <cmath>

#include "kernels/contact/bond.hpp"
#include "kernels/contact/coulomb_slip.hpp"
#include "kernels/contact/geometry.hpp"

namespace dem {

// Rayleigh timestep of a ball (Li, Xu & Thornton, Powder Technol. 160, 2005; Thornton 2015):
// dt_R = pi R sqrt(rho / G) / (0.1631 nu + 0.8766), with G the shear modulus.
KOKKOS_INLINE_FUNCTION double rayleigh_time(double radius, double density, double shear_modulus,
                                            double poisson) {
  return 3.141592653589793 * radius * std::sqrt(density / shear_modulus) /
         (0.1631 * poisson + 0.8766);
}

struct HertzMindlinLaw {
  static constexpr bool kBonds = false;
  static constexpr bool kRayleighTimestep = true;  // critical step from rayleigh_time
  Real e_star = 0;                                 // Pa, effective Young's modulus E* of the pair
  Real g_star = 0;                                 // Pa, effective shear modulus G* of the pair
  Real mu = 0;                                     // Coulomb friction coefficient
  Real beta = 0;  // restitution damping coefficient (<= 0), restitution_beta
  // Ball material, for the Rayleigh timestep only (0 at walls).
  Real shear_modulus = 0;  // Pa, G = E / (2 (1 + nu))
  Real poisson = 0;        // -, nu

  struct History {
    Vec3View shear;           // N, elastic shear force on the second entity
    RealView reduced_radius;  // m, R* of the last force evaluation (stored energy)
    template <class F>
    void each(F&& f) const {
      f("shear", shear);
      f("reduced_radius", reduced_radius);
    }
  };

  static History allocate(int capacity) {
    return {Vec3View("hertz_shear", capacity), RealView("hertz_reduced_radius", capacity)};
  }

  KOKKOS_INLINE_FUNCTION static void reset(const History& h, int k) {
    h.shear(k, 0) = h.shear(k, 1) = h.shear(k, 2) = 0;
    h.reduced_radius(k) = 0;
  }
  KOKKOS_INLINE_FUNCTION static void release(const History& h, int k) { reset(h, k); }
  KOKKOS_INLINE_FUNCTION static void copy(const History& from, int a, const History& to, int b) {
    to.shear(b, 0) = from.shear(a, 0);
    to.shear(b, 1) = from.shear(a, 1);
    to.shear(b, 2) = from.shear(a, 2);
    to.reduced_radius(b) = from.reduced_radius(a);
  }
  KOKKOS_INLINE_FUNCTION bool engaged(const History&, int, Real overlap) const {
    return overlap > 0;
  }
  KOKKOS_INLINE_FUNCTION bool uses_mass() const { return beta != 0; }
  void prepare(Real) {}
  KOKKOS_INLINE_FUNCTION int bond_state(const History&, int) const { return kUnbonded; }
  KOKKOS_INLINE_FUNCTION static V3 shear_force(const History& h, int k) {
    return load3(h.shear, k);
  }
  // No overlap-free stiffness exists: the timestep is the Rayleigh one (kRayleighTimestep).
  KOKKOS_INLINE_FUNCTION Real normal_stiffness() const { return 0; }
  KOKKOS_INLINE_FUNCTION Real shear_stiffness() const { return 0; }
  KOKKOS_INLINE_FUNCTION Real normal_stiffness(const History&, int) const { return 0; }
  KOKKOS_INLINE_FUNCTION Real shear_stiffness(const History&, int) const { return 0; }

  // R* of the contact from the lever arms l = R - U/2 (lj = 0 at a wall: R* = Ri).
  KOKKOS_INLINE_FUNCTION static Real reduced_radius(const ContactGeometry& g) {
    const Real ri = g.li + Real(0.5) * g.overlap;
    if (g.lj <= 0) return ri;
    const Real rj = g.lj + Real(0.5) * g.overlap;
    return ri * rj / (ri + rj);
  }

  KOKKOS_FORCEINLINE_FUNCTION V3 force(const History& h, int k, const ContactGeometry& g,
                                       Real dt) const {
    const Real r_star = reduced_radius(g);
    h.reduced_radius(k) = r_star;
    return force(h.shear, k, g, r_star, dt);
  }

  // The law on the elastic shear force `shear` (k: its row) for the reduced radius r_star;
  // shared with the ball-wall law (kernels/contact/wall_law.hpp).
  KOKKOS_FORCEINLINE_FUNCTION V3 force(const Vec3View& shear, int k, const ContactGeometry& g,
                                       Real r_star, Real dt) const {
    const V3 n = g.n;
    const Real u = g.overlap;
    const Real a = dsqrt(r_star * u);  // contact radius
    const Real sn = 2 * e_star * a, st = 8 * g_star * a;
    V3 fs = rotate_into_plane(load3(shear, k), n, g.spin, dt);
    const Real vn = dot(g.vrel, n);
    const V3 vs = g.vrel - vn * n;
    fs = fs - (st * dt) * vs;

    Real fn = Real(4.0 / 3.0) * e_star * a * u;  // 4/3 E* sqrt(R*) U^(3/2)
    V3 fs_total = fs;
    if (uses_mass()) {
      const Real c = Real(-2 * 0.9128709291752769) * beta;  // -2 sqrt(5/6) beta >= 0
      const Real root_m = dsqrt(g.m_eff);
      fn -= c * dsqrt(sn) * root_m * vn;
      if (fn < 0) fn = 0;  // no pull
      fs_total = fs - (c * dsqrt(st) * root_m) * vs;
    }

    coulomb_slip(mu * fn, fs, fs_total);
    store3(shear, k, fs);
    return fn * n + fs_total;
  }

  // Stored energy at overlap U for reduced radius r_star, elastic shear force fs.
  KOKKOS_INLINE_FUNCTION Real energy(V3 fs, Real r_star, Real overlap) const {
    if (overlap <= 0) return 0;
    const Real a = dsqrt(r_star * overlap);
    Real e = Real(8.0 / 15.0) * e_star * a * overlap * overlap;
    const Real st = 8 * g_star * a;
    if (st > 0) e += Real(0.5) * norm2(fs) / st;
    return e;
  }

  // Normal 2/5 Fn U = 8/15 E* sqrt(R*) U^(5/2); shear |Fs|^2 / (2 St) with St = 8 G* sqrt(R* U)
  // (the spring energy of the incremental no-slip law at the current stiffness).
  KOKKOS_INLINE_FUNCTION Real stored_energy(const History& h, int k, Real overlap) const {
    return energy(load3(h.shear, k), h.reduced_radius(k), overlap);
  }
};

}  // namespace dem
