// The AVX-512 lane type of kernels/lane.hpp: D8 holds eight doubles, M8 a mask of eight
// lanes. Each operator is the IEEE operation of its scalar counterpart, with the predicate
// the scalar comparison has (ordered, quiet: a NaN compares false, and !(a <= b) is true),
// so a law template instantiated on D8 computes, lane by lane, the bits of its Real
// instantiation.
#pragma once

#include "kernels/lane.hpp"
#include "kernels/simd_avx512.hpp"

#ifdef DEM_HAVE_AVX512

DEM_AVX512_WARNINGS_OFF
namespace dem::simd {

struct M8 {
  __mmask8 bits;
};
inline M8 operator&&(M8 a, M8 b) { return {static_cast<__mmask8>(a.bits & b.bits)}; }
inline M8 operator||(M8 a, M8 b) { return {static_cast<__mmask8>(a.bits | b.bits)}; }
inline M8 operator!(M8 a) { return {static_cast<__mmask8>(~a.bits)}; }

struct D8 {
  __m512d v;
  D8() = default;
  D8(__m512d x) : v(x) {}                          // NOLINT: the register as a lane value
  explicit D8(double x) : v(_mm512_set1_pd(x)) {}  // a constant in every lane
};

inline D8 operator+(D8 a, D8 b) { return _mm512_add_pd(a.v, b.v); }
inline D8 operator-(D8 a, D8 b) { return _mm512_sub_pd(a.v, b.v); }
inline D8 operator*(D8 a, D8 b) { return _mm512_mul_pd(a.v, b.v); }
inline D8 operator/(D8 a, D8 b) { return _mm512_div_pd(a.v, b.v); }
inline D8 operator-(D8 a) { return _mm512_xor_pd(a.v, _mm512_set1_pd(-0.0)); }  // sign flip

inline M8 operator<(D8 a, D8 b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_LT_OQ)}; }
inline M8 operator<=(D8 a, D8 b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_LE_OQ)}; }
inline M8 operator>(D8 a, D8 b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_GT_OQ)}; }
inline M8 operator>=(D8 a, D8 b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_GE_OQ)}; }
inline M8 operator==(D8 a, D8 b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_EQ_OQ)}; }

inline D8 select(M8 m, D8 if_true, D8 if_false) {
  return _mm512_mask_blend_pd(m.bits, if_false.v, if_true.v);
}
// Both branches run; a value type with several lanes has its own select (found by ADL).
template <class FA, class FB>
inline auto choose(M8 m, const FA& if_true, const FB& if_false) {
  return select(m, if_true(), if_false());
}
inline D8 lsqrt(D8 x) { return _mm512_sqrt_pd(x.v); }

// 3-vectors of eight lanes in the operator form of V3 (kernels/vec3.hpp).
inline W3 operator-(W3 a, W3 b) { return sub(a, b); }
inline W3 operator*(D8 s, W3 a) { return mul(s.v, a); }

}  // namespace dem::simd
DEM_AVX512_WARNINGS_ON

#endif
