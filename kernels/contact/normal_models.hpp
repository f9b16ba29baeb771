// Normal-direction models of the composed bitumen laws (kernels/contact/composed_law.hpp).
// Each returns the normal force on the second entity along +n (> 0 repulsive) for the
// overlap U (> 0 compression, < 0 separation of a bonded pair) and keeps its own state.
//   SplitLinearNormal      SPEC 5.2: Kc U in compression, Kt U in tension.
//   BurgersNormal<E, F>    SPEC 5.4: Burgers in tension; in compression Burgers (default
//                          model, E = false) or elastic Ec U (modified model, E = true);
//                          F = true scales the tensile set by the film factor (SPEC 5.5).
#pragma once

#include "kernels/contact/burgers.hpp"
#include "kernels/contact/film.hpp"

namespace dem {

struct SplitLinearNormal {
  Real kc = 0;  // N/m, compression
  Real kt = 0;  // N/m, tension (bonded only)

  struct History {
    template <class F>
    void each(F&&) const {}
  };
  static History allocate(int) { return {}; }
  KOKKOS_INLINE_FUNCTION static void reset(const History&, int) {}
  KOKKOS_INLINE_FUNCTION static void copy(const History&, int, const History&, int) {}
  void prepare(Real) {}

  KOKKOS_FORCEINLINE_FUNCTION Real update(const History&, int, Real u, Real) const {
    return (u > 0 ? kc : kt) * u;
  }
  KOKKOS_INLINE_FUNCTION static void relax(const History&, int) {}
  KOKKOS_INLINE_FUNCTION Real stiffness() const { return kc > kt ? kc : kt; }
  KOKKOS_INLINE_FUNCTION Real stiffness(const History&, int) const { return stiffness(); }
  KOKKOS_INLINE_FUNCTION Real energy(const History&, int, Real u) const {
    return Real(0.5) * (u > 0 ? kc : kt) * u * u;
  }
};

// The two Burgers elements (compression, tension) each act only on their side of U = 0 and
// each starts relaxed (f = uk = 0) at U = 0 whenever the contact enters its side; the
// element of the other side is discarded. A new contact starts relaxed at U = 0 too, so a
// contact that forms (or is handed to this law) with an overlap U0 is loaded by U0 in one
// step: the instantaneous response U0/C ~ Km U0 of the Maxwell spring.
template <bool ElasticCompression, bool Film>
struct BurgersNormal {
  BurgersParams compression;  // default model
  Real ec = 0;                // N/m, modified model: compression is Ec U
  BurgersParams tension;
  FilmParams film;
  BurgersStep compression_step, tension_step;  // coefficients for dt, set by prepare()
  Real dt = 0;

  struct History {
    RealView f;       // N, element force (> 0 compressive)
    RealView uk;      // m, Kelvin displacement of the active element
    RealView u_prev;  // m, overlap of the previous step
    FilmHistory film;
    template <class F>
    void each(F&& f) const {
      f("f", this->f);
      f("uk", uk);
      f("u_prev", u_prev);
      if constexpr (Film) film.each(f);
    }
  };
  static History allocate(int cap) {
    History h{RealView("burgers_n_f", cap),
              RealView("burgers_n_uk", cap),
              RealView("burgers_n_u", cap),
              {}};
    if constexpr (Film)
      h.film = {RealView("film_half_thickness", cap), RealView("film_aspect_ratio", cap)};
    return h;
  }
  KOKKOS_INLINE_FUNCTION static void reset(const History& h, int k) {
    h.f(k) = h.uk(k) = h.u_prev(k) = 0;
    if constexpr (Film) h.film.half_thickness(k) = h.film.aspect_ratio(k) = 0;
  }
  KOKKOS_INLINE_FUNCTION static void copy(const History& a, int i, const History& b, int j) {
    b.f(j) = a.f(i), b.uk(j) = a.uk(i), b.u_prev(j) = a.u_prev(i);
    if constexpr (Film) {
      b.film.half_thickness(j) = a.film.half_thickness(i);
      b.film.aspect_ratio(j) = a.film.aspect_ratio(i);
    }
  }
  void prepare(Real step) {
    dt = step;
    if constexpr (!ElasticCompression)
      compression_step = burgers_step_coefficients(compression, dt);
    tension_step = burgers_step_coefficients(tension, dt);
    if constexpr (Film) film.prepare();
  }

  KOKKOS_INLINE_FUNCTION Real tension_scale(const History& h, int k) const {
    if constexpr (Film) {
      // Not formed (A = 0) or squeezed shut (A = -1, compression only): the fresh film's 1.
      const Real a = h.film.aspect_ratio(k);
      return a <= 0 ? Real(1) : film_scale(film, a);
    } else {
      return 1;
    }
  }

  KOKKOS_FORCEINLINE_FUNCTION Real update(const History& h, int k, Real u, Real) const {
    const Real u0 = h.u_prev(k);
    h.u_prev(k) = u;
    if constexpr (Film) film_advance(film, h.film, k, -(u - u0));
    Real f = h.f(k), uk = h.uk(k);
    if (u > 0) {
      if (u0 <= 0) f = uk = 0;
      if constexpr (ElasticCompression) {
        h.f(k) = h.uk(k) = 0;
        return ec * u;
      } else {
        burgers_advance(compression_step, u - dmax(u0, Real(0)), f, uk);
      }
    } else {
      if (u0 > 0) f = uk = 0;
      const Real du = u - dmin(u0, Real(0));
      if constexpr (Film)
        burgers_advance(scaled_step(tension_step, tension_scale(h, k)), du, f, uk);
      else
        burgers_advance(tension_step, du, f, uk);
    }
    h.f(k) = f;
    h.uk(k) = uk;
    return f;
  }

  // An unbonded contact cannot pull: its element is relaxed at the current overlap.
  KOKKOS_INLINE_FUNCTION static void relax(const History& h, int k) { h.f(k) = h.uk(k) = 0; }

  // Instantaneous stiffness (SPEC 4): the Maxwell spring of either side (Ec in compression
  // for the modified model), the tensile one scaled by the film factor.
  KOKKOS_INLINE_FUNCTION Real stiffness(const History& h, int k) const {
    const Real kc = ElasticCompression ? ec : compression.km;
    const Real kt = tension.km * tension_scale(h, k);
    return kc > kt ? kc : kt;
  }
  // A fresh contact (film at A_init).
  KOKKOS_INLINE_FUNCTION Real stiffness() const {
    const Real kc = ElasticCompression ? ec : compression.km;
    return kc > tension.km ? kc : tension.km;
  }
  KOKKOS_INLINE_FUNCTION Real energy(const History& h, int k, Real u) const {
    if (u > 0 && ElasticCompression) return Real(0.5) * ec * u * u;
    BurgersParams p = u > 0 ? compression : tension.scaled(tension_scale(h, k));
    return burgers_energy(p, h.f(k), h.uk(k));
  }
};

}  // namespace dem
