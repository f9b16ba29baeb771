// Bitumen film geometry factor (SPEC 5.5, Eq. 2.17-2.18, 6.4-6.6). The film between two
// grains is a disc of half-thickness T and aspect ratio A = d/T; incompressibility keeps
// d^2 T constant, so a change dU of the normal separation gives
//   T <- T + dU/2,   A <- A [T / (T + dU/2)]^(3/2)   (i.e. A = A_init (T0/T)^(3/2)).
// The stiffening factor T_TF(A) = (A/A0)^((n+1)/n) + 1 scales the tensile Burgers
// parameters by T_TF(A)/T_TF(A_init): a film that thickens as the grains separate softens.
#pragma once

#include "kernels/math.hpp"
#include "kernels/types.hpp"

namespace dem {

struct FilmParams {
  Real half_thickness = 5.0e-5;  // m, T0 when the film forms (film thickness 2 T0 = 0.1 mm)
  Real aspect_ratio = 10;        // A_init = d/T at formation
  Real a0 = 3.1;                 // A0 of the stiffening factor
  Real creep_exponent = 1;       // n (1 in the linear range)
  Real initial_factor = 0;       // T_TF(A_init), set by prepare()

  KOKKOS_INLINE_FUNCTION Real stiffening(Real a) const {
    const Real r = a / a0;
    // n = 1 (the linear range, every scene of the study) squares: pow costs as much as the
    // rest of the contact update.
    if (creep_exponent == 1) return r * r + 1;
    return dpow(r, (creep_exponent + 1) / creep_exponent) + 1;
  }
  void prepare() { initial_factor = stiffening(aspect_ratio); }
};

// Per-contact film state: half-thickness T and aspect ratio A. A film that has not formed
// yet holds A = 0; it forms at the first update with T = T0, A = A_init.
struct FilmHistory {
  RealView half_thickness;  // m
  RealView aspect_ratio;
  template <class F>
  void each(F&& f) const {
    f("film_half_thickness", half_thickness);
    f("film_aspect_ratio", aspect_ratio);
  }
};

// x^(3/2) for x > 0 as x sqrt(x): one square root instead of a pow call (within 1.5 ulp).
KOKKOS_INLINE_FUNCTION Real pow_three_halves(Real x) { return x * dsqrt(x); }

// Advances the film by the separation change dU (m, > 0 opening). A film squeezed to
// T <= 0 (an overlap of 2 T0 beyond formation) has no aspect ratio: A is marked -1 and
// recomputed from A_init (T0/T)^(3/2) once T > 0 again.
KOKKOS_INLINE_FUNCTION void film_advance(const FilmParams& p, const FilmHistory& h, int k,
                                         Real dU) {
  Real a = h.aspect_ratio(k);
  if (a == 0) {
    h.half_thickness(k) = p.half_thickness;
    h.aspect_ratio(k) = p.aspect_ratio;
    return;
  }
  const Real t = h.half_thickness(k);
  const Real t_new = t + Real(0.5) * dU;
  if (t_new <= 0)
    a = -1;
  else if (a > 0)
    a = a * pow_three_halves(t / t_new);
  else
    a = p.aspect_ratio * pow_three_halves(p.half_thickness / t_new);
  h.half_thickness(k) = t_new;
  h.aspect_ratio(k) = a;
}

// T_TF(A)/T_TF(A_init): the factor applied to the tensile Burgers parameters.
KOKKOS_INLINE_FUNCTION Real film_scale(const FilmParams& p, Real aspect_ratio) {
  return p.stiffening(aspect_ratio) / p.initial_factor;
}

}  // namespace dem
