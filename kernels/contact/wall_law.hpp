// Ball-wall contact law: the linear law (SPEC 5.1) or, when `hertz.e_star > 0`, Hertz-
// Mindlin (kernels/contact/hertz_mindlin.hpp) with R* = the ball radius (a wall is flat).
// One type for every wall, so that the engine keeps one wall-state layout (the elastic
// shear force); a linear wall pays one predictable branch, and its arithmetic is unchanged.
#pragma once

#include "kernels/contact/hertz_mindlin.hpp"
#include "kernels/contact/linear.hpp"

namespace dem {

struct WallLaw : LinearLaw {
  HertzMindlinLaw hertz;  // e_star > 0: Hertz-Mindlin (kn, ks, zeta unused, 0)

  KOKKOS_INLINE_FUNCTION bool is_hertz() const { return hertz.e_star > 0; }

  KOKKOS_FORCEINLINE_FUNCTION V3 force(const History& h, int k, const ContactGeometry& g,
                                       Real dt) const {
    if (is_hertz()) return hertz.force(h.shear, k, g, g.li + Real(0.5) * g.overlap, dt);
    return LinearLaw::force(h, k, g, dt);
  }
  // Stored energy of ball k of radius `radius` at overlap U.
  KOKKOS_INLINE_FUNCTION Real stored_energy(const History& h, int k, Real overlap,
                                            Real radius) const {
    if (is_hertz()) return hertz.energy(load3(h.shear, k), radius, overlap);
    return LinearLaw::stored_energy(h, k, overlap);
  }
};

}  // namespace dem
