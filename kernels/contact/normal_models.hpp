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
    if constexpr (Film)
      return film_tension_scale(film, h.film.aspect_ratio(k));
    else
      return 1;
  }

  // The normal update on a lane type (kernels/lane.hpp), the one source for the generic and
  // the vector kernel: from the element state (f, uk) of the previous step, the overlap u0
  // of the previous step and u of this one, and (film models) the film's aspect ratio after
  // this step's film_advanced, the normal force and the element's new state.
  template <class L>
  struct Steps {  // the coefficients for dt in every lane
    BurgersStepOf<L> compression, tension;
  };
  template <class L>
  KOKKOS_FORCEINLINE_FUNCTION Steps<L> steps() const {
    return {lanes_of<L>(compression_step), lanes_of<L>(tension_step)};
  }
  template <class L>
  KOKKOS_FORCEINLINE_FUNCTION BurgersElementOf<L> element_step(const Steps<L>& c, L u, L u0, L f,
                                                               L uk, L aspect_ratio) const {
    return choose(
        u > L(0),
        [&] {
          if constexpr (ElasticCompression) {
            return BurgersElementOf<L>{L(ec) * u, L(0), L(0)};
          } else {
            // Each side's element starts relaxed when the contact enters that side.
            L fc = select(u0 <= L(0), L(0), f), ukc = select(u0 <= L(0), L(0), uk);
            burgers_advance(c.compression, u - lmax(u0, L(0)), fc, ukc);
            return BurgersElementOf<L>{fc, fc, ukc};
          }
        },
        [&] {
          L ft = select(u0 > L(0), L(0), f), ukt = select(u0 > L(0), L(0), uk);
          const L du = u - lmin(u0, L(0));
          if constexpr (Film)
            burgers_advance(scaled_step(c.tension, film_tension_scale(film, aspect_ratio)), du, ft,
                            ukt);
          else
            burgers_advance(c.tension, du, ft, ukt);
          return BurgersElementOf<L>{ft, ft, ukt};
        });
  }

  KOKKOS_FORCEINLINE_FUNCTION Real update(const History& h, int k, Real u, Real) const {
    const Real u0 = h.u_prev(k);
    h.u_prev(k) = u;
    Real aspect_ratio = 0;
    if constexpr (Film) {
      const FilmStateOf<Real> film_now = film_advanced(
          film, FilmStateOf<Real>{h.film.half_thickness(k), h.film.aspect_ratio(k)}, -(u - u0));
      h.film.half_thickness(k) = film_now.half_thickness;
      h.film.aspect_ratio(k) = aspect_ratio = film_now.aspect_ratio;
    }
    const BurgersElementOf<Real> e =
        element_step(steps<Real>(), u, u0, h.f(k), h.uk(k), aspect_ratio);
    h.f(k) = e.f;
    h.uk(k) = e.uk;
    return e.force;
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
