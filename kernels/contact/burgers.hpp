// Burgers element (SPEC 5.4, Eq. 3.14-3.30): a Kelvin element (spring Kk parallel to dashpot
// Ck) in series with a Maxwell element (spring Km, dashpot Cm), advanced with the centred
// (trapezoidal) update of the SPEC. `f` is the element force for the displacement
// convention of its caller (f > 0 resists a positive displacement), `uk` the Kelvin
// displacement; the Maxwell displacement follows from u = uk + um and is not needed.
#pragma once

#include <type_traits>

#include "kernels/lane.hpp"

namespace dem {

struct BurgersParams {
  Real km = 0;  // N/m, Maxwell spring (K0 of the study's tables; the instantaneous stiffness)
  Real cm = 0;  // N s/m, Maxwell dashpot (C_inf)
  Real kk = 0;  // N/m, Kelvin spring (K1)
  Real ck = 0;  // N s/m, Kelvin dashpot (C1)

  KOKKOS_INLINE_FUNCTION BurgersParams scaled(Real s) const {
    return {km * s, cm * s, kk * s, ck * s};
  }
};

// Loop-invariant coefficients of one step dt:
//   A = 1 + Kk dt/(2 Ck),  B = 1 - Kk dt/(2 Ck),
//   C = dt/(2 Ck A) + 1/Km + dt/(2 Cm),  D = dt/(2 Ck A) - 1/Km + dt/(2 Cm).
// On a lane type L (kernels/lane.hpp); BurgersStep is the one-pair set.
template <class L>
struct BurgersStepOf {
  L inv_c = L(0);       // 1/C
  L d = L(0);           // D
  L kelvin_mix = L(0);  // 1 - B/A
  L b_over_a = L(0);    // B/A
  L h_over_a = L(0);    // dt/(2 Ck A)
};
using BurgersStep = BurgersStepOf<Real>;

// The same coefficients in every lane of L.
template <class L>
KOKKOS_FORCEINLINE_FUNCTION BurgersStepOf<L> lanes_of(const BurgersStep& s) {
  return {L(s.inv_c), L(s.d), L(s.kelvin_mix), L(s.b_over_a), L(s.h_over_a)};
}

KOKKOS_INLINE_FUNCTION BurgersStep burgers_step_coefficients(const BurgersParams& p, Real dt) {
  const Real h = dt / (2 * p.ck);
  const Real a = 1 + p.kk * h;
  const Real b = 1 - p.kk * h;
  const Real maxwell = 1 / p.km + dt / (2 * p.cm);
  BurgersStep s;
  s.h_over_a = h / a;
  s.inv_c = 1 / (s.h_over_a + maxwell);
  s.d = s.h_over_a - 2 / p.km + maxwell;
  s.b_over_a = b / a;
  s.kelvin_mix = 1 - s.b_over_a;
  return s;
}

// The coefficients for every parameter scaled by `scale` (the film factor, SPEC 5.5) from
// those of the unscaled ones: Kk/Ck and so A and B do not change, and
//   1/C -> scale/C,  D -> D/scale,  dt/(2 Ck A) -> dt/(2 Ck A)/scale.
// One division per contact and step instead of the six of burgers_step_coefficients.
template <class L>
KOKKOS_FORCEINLINE_FUNCTION BurgersStepOf<L> scaled_step(const BurgersStepOf<L>& s,
                                                         std::type_identity_t<L> scale) {
  const L inv = L(1) / scale;
  BurgersStepOf<L> out = s;
  out.inv_c = s.inv_c * scale;
  out.d = s.d * inv;
  out.h_over_a = s.h_over_a * inv;
  return out;
}

// One centred step for a displacement increment du = u(t+1) - u(t):
//   f(t+1)  = [du + (1 - B/A) uk(t) - D f(t)] / C
//   uk(t+1) = [B uk(t) + dt/(2 Ck) (f(t+1) + f(t))] / A
template <class L>
KOKKOS_FORCEINLINE_FUNCTION void burgers_advance(const BurgersStepOf<L>& s,
                                                 std::type_identity_t<L> du, L& f, L& uk) {
  const L f_new = (du + s.kelvin_mix * uk - s.d * f) * s.inv_c;
  uk = s.b_over_a * uk + s.h_over_a * (f_new + f);
  f = f_new;
}

// One element's state after a step and the force it gives, on a lane type.
template <class L>
struct BurgersElementOf {
  L force, f, uk;  // N; the element force and Kelvin displacement (m) it now holds
};
template <class M, class L>
KOKKOS_FORCEINLINE_FUNCTION BurgersElementOf<L> select(M m, const BurgersElementOf<L>& a,
                                                       const BurgersElementOf<L>& b) {
  return {select(m, a.force, b.force), select(m, a.f, b.f), select(m, a.uk, b.uk)};
}

// Elastic energy held by the two springs: f^2/(2 Km) + Kk uk^2 / 2.
KOKKOS_INLINE_FUNCTION Real burgers_energy(const BurgersParams& p, Real f, Real uk) {
  return Real(0.5) * f * f / p.km + Real(0.5) * p.kk * uk * uk;
}

}  // namespace dem
