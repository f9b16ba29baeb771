// Lane types: the contact-law physics (kernels/contact/burgers.hpp, film.hpp,
// normal_models.hpp, composed_law.hpp) is written once, as templates over a lane type L.
//   Real        one pair per call: the generic kernels of every backend (GPU included);
//   simd::D8    eight pairs in one AVX-512 register: the CPU fast path
//               (kernels/simd_lane_avx512.hpp, kernels/contact/burgers_avx512.hpp).
// A law function uses only what both provide: + - * / and unary -, the comparisons (a bool
// for Real, a lane mask for D8), && || ! on those, L(x) to broadcast a constant, and
//   select(m, a, b)     m ? a : b, lane by lane (both values already computed);
//   choose(m, fa, fb)   m ? fa() : fb(): a scalar evaluates one branch, lanes both and
//                       select, so a branch is written once and costs nothing where unused;
//   lsqrt, lmin, lmax   as dsqrt, dmin, dmax (kernels/math.hpp).
// Every lane operation is the IEEE operation of its scalar counterpart (no fused
// multiply-add, -ffp-contract=off), so the two instantiations give the same bits.
#pragma once

#include <type_traits>

#include "kernels/math.hpp"
#include "kernels/types.hpp"

namespace dem {

KOKKOS_FORCEINLINE_FUNCTION Real select(bool m, Real if_true, Real if_false) {
  return m ? if_true : if_false;
}

template <class FA, class FB>
KOKKOS_FORCEINLINE_FUNCTION auto choose(bool m, const FA& if_true, const FB& if_false) {
  return m ? if_true() : if_false();
}

KOKKOS_FORCEINLINE_FUNCTION Real lsqrt(Real x) { return dsqrt(x); }

// dmin / dmax spelled with select, so that lanes have them too.
template <class L>
KOKKOS_FORCEINLINE_FUNCTION L lmin(L a, L b) {
  return select(a < b, a, b);
}
template <class L>
KOKKOS_FORCEINLINE_FUNCTION L lmax(L a, L b) {
  return select(a > b, a, b);
}

// True for the one-pair lane (Real): where a law has a path the vector kernel never takes
// (a pow of a general film exponent), it is compiled for Real only.
template <class L>
inline constexpr bool kScalarLane = std::is_same_v<L, Real>;

}  // namespace dem
