// Bitumen film geometry factor (SPEC 5.5, Eq. 2.17-2.18, 6.4-6.6). The film between two
// grains is a disc of half-thickness T and aspect ratio A = d/T; incompressibility keeps
// d^2 T constant, so a change dU of the normal separation gives
//   T <- T + dU/2,   A <- A [T / (T + dU/2)]^(3/2)   (i.e. A = A_init (T0/T)^(3/2)).
// The stiffening factor T_TF(A) = (A/A0)^((n+1)/n) + 1 scales the tensile Burgers
// parameters by T_TF(A)/T_TF(A_init): a film that thickens as the grains separate softens.
#pragma once

#include "kernels/lane.hpp"

namespace dem {

struct FilmParams {
  Real half_thickness = 5.0e-5;  // m, T0 when the film forms (film thickness 2 T0 = 0.1 mm)
  Real aspect_ratio = 10;        // A_init = d/T at formation
  Real a0 = 3.1;                 // A0 of the stiffening factor
  Real creep_exponent = 1;       // n (1 in the linear range)
  Real initial_factor = 0;       // T_TF(A_init), set by prepare()

  // On lanes (kernels/lane.hpp): the vector kernel runs only n = 1 (burgers_avx512_applies).
  template <class L>
  KOKKOS_INLINE_FUNCTION L stiffening(L a) const {
    const L r = a / L(a0);
    // n = 1 (the linear range, every scene of the study) squares: pow costs as much as the
    // rest of the contact update.
    if constexpr (kScalarLane<L>) {
      if (creep_exponent != 1) return dpow(r, (creep_exponent + 1) / creep_exponent) + 1;
    }
    return r * r + L(1);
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
template <class L>
KOKKOS_FORCEINLINE_FUNCTION L pow_three_halves(L x) {
  return x * lsqrt(x);
}

// One contact's film (T, A) on a lane type.
template <class L>
struct FilmStateOf {
  L half_thickness, aspect_ratio;
};
template <class M, class L>
KOKKOS_FORCEINLINE_FUNCTION FilmStateOf<L> select(M m, const FilmStateOf<L>& a,
                                                  const FilmStateOf<L>& b) {
  return {select(m, a.half_thickness, b.half_thickness), select(m, a.aspect_ratio, b.aspect_ratio)};
}

// The film advanced by the separation change dU (m, > 0 opening). A film not formed yet
// (A = 0) forms with T0, A_init. A film squeezed to T <= 0 (an overlap of 2 T0 beyond
// formation) has no aspect ratio: A is marked -1 and recomputed from A_init (T0/T)^(3/2)
// once T > 0 again.
template <class L>
KOKKOS_FORCEINLINE_FUNCTION FilmStateOf<L> film_advanced(const FilmParams& p, FilmStateOf<L> s,
                                                         L dU) {
  const L a = s.aspect_ratio, t = s.half_thickness;
  return choose(
      a == L(0),
      [&] {
        return FilmStateOf<L>{L(p.half_thickness), L(p.aspect_ratio)};
      },
      [&] {
        const L t_new = t + L(0.5) * dU;
        const L a_new = choose(
            t_new <= L(0), [&] { return L(-1); },
            [&] {
              return choose(
                  a > L(0), [&] { return a * pow_three_halves(t / t_new); },
                  [&] {
                    return L(p.aspect_ratio) * pow_three_halves(L(p.half_thickness) / t_new);
                  });
            });
        return FilmStateOf<L>{t_new, a_new};
      });
}

// T_TF(A)/T_TF(A_init): the factor applied to the tensile Burgers parameters.
template <class L>
KOKKOS_INLINE_FUNCTION L film_scale(const FilmParams& p, L aspect_ratio) {
  return p.stiffening(aspect_ratio) / L(p.initial_factor);
}

// The factor of the tensile element: a film not formed (A = 0) or squeezed shut (A = -1,
// compression only) has the fresh film's 1.
template <class L>
KOKKOS_FORCEINLINE_FUNCTION L film_tension_scale(const FilmParams& p, L aspect_ratio) {
  return choose(
      aspect_ratio <= L(0), [] { return L(1); }, [&] { return film_scale(p, aspect_ratio); });
}

}  // namespace dem
