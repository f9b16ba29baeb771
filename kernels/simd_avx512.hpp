// AVX-512 helpers shared by the CPU fast paths (kernels/contact/linear_avx512.hpp,
// kernels/contact/burgers_avx512.hpp, kernels/integrate_avx512.hpp): eight doubles per
// register, each helper performing exactly the floating-point operations of its scalar
// counterpart in kernels/vec3.hpp and kernels/box.hpp, in the same order and with no fused
// multiply-add, so a fast path that uses them gives results bit-identical to the generic code.
#pragma once

#if defined(__AVX512F__) && defined(__AVX512DQ__) && !defined(DEM_SINGLE_PRECISION) && \
    !defined(DEM_NO_SIMD)
#define DEM_HAVE_AVX512 1

#include <immintrin.h>

// GCC 12 reports its own _mm512_undefined_* placeholders (self-initialised) as (maybe)
// uninitialised wherever the intrinsics inline; the headers built on these helpers turn the
// false positive off between push and pop.
#if defined(__GNUC__) && !defined(__clang__)
#define DEM_AVX512_WARNINGS_OFF                                                              \
  _Pragma("GCC diagnostic push") _Pragma("GCC diagnostic ignored \"-Wmaybe-uninitialized\"") \
      _Pragma("GCC diagnostic ignored \"-Wuninitialized\"")
#define DEM_AVX512_WARNINGS_ON _Pragma("GCC diagnostic pop")
#else
#define DEM_AVX512_WARNINGS_OFF
#define DEM_AVX512_WARNINGS_ON
#endif

DEM_AVX512_WARNINGS_OFF
namespace dem::simd {

struct W3 {
  __m512d x, y, z;
};

inline __m512d add(__m512d a, __m512d b) { return _mm512_add_pd(a, b); }
inline __m512d sub(__m512d a, __m512d b) { return _mm512_sub_pd(a, b); }
inline __m512d mul(__m512d a, __m512d b) { return _mm512_mul_pd(a, b); }
inline __m512d set1(double a) { return _mm512_set1_pd(a); }
inline W3 add(W3 a, W3 b) { return {add(a.x, b.x), add(a.y, b.y), add(a.z, b.z)}; }
inline W3 sub(W3 a, W3 b) { return {sub(a.x, b.x), sub(a.y, b.y), sub(a.z, b.z)}; }
inline W3 mul(__m512d s, W3 a) { return {mul(s, a.x), mul(s, a.y), mul(s, a.z)}; }
// (a.x b.x + a.y b.y) + a.z b.z, as dem::dot.
inline __m512d dot(W3 a, W3 b) { return add(add(mul(a.x, b.x), mul(a.y, b.y)), mul(a.z, b.z)); }
inline W3 cross(W3 a, W3 b) {
  return {sub(mul(a.y, b.z), mul(a.z, b.y)), sub(mul(a.z, b.x), mul(a.x, b.z)),
          sub(mul(a.x, b.y), mul(a.y, b.x))};
}
inline W3 blend(__mmask8 m, W3 a, W3 b) {  // m ? b : a
  return {_mm512_mask_blend_pd(m, a.x, b.x), _mm512_mask_blend_pd(m, a.y, b.y),
          _mm512_mask_blend_pd(m, a.z, b.z)};
}
inline W3 zero3() { return {_mm512_setzero_pd(), _mm512_setzero_pd(), _mm512_setzero_pd()}; }

// 3-vectors of 8 items at idx3 = 3 * index (row-major n x 3 storage).
inline W3 gather3(const double* base, __m256i idx3) {
  return {_mm512_i32gather_pd(idx3, base, 8), _mm512_i32gather_pd(idx3, base + 1, 8),
          _mm512_i32gather_pd(idx3, base + 2, 8)};
}

// The first balls of eight consecutive pairs (the list is sorted by first ball) usually
// span a few consecutive balls: then two vector loads and a permutation fetch their rows,
// which costs far less than a gather. `d1` holds each lane's ball minus `base`, `d3` = 3 d1.
struct NearRows {
  bool near;
  int base;
  __m512i d1, d3;
};
inline NearRows near_rows(const int* first, int k0, int n, __m256i vi) {
  NearRows r;
  r.base = first[k0];
  r.near = first[k0 + 7] - r.base <= 4 && r.base + 8 <= n;  // 3 d1 + 2 <= 14; loads in range
  r.d1 = _mm512_cvtepi32_epi64(_mm256_sub_epi32(vi, _mm256_set1_epi32(r.base)));
  r.d3 = _mm512_add_epi64(_mm512_add_epi64(r.d1, r.d1), r.d1);
  return r;
}
inline W3 rows3(const NearRows& r, const double* a, __m256i idx3) {
  if (!r.near) return gather3(a, idx3);
  const double* p = a + 3 * r.base;
  const __m512d lo = _mm512_loadu_pd(p), hi = _mm512_loadu_pd(p + 8);
  const __m512i one = _mm512_set1_epi64(1);
  const __m512i d3y = _mm512_add_epi64(r.d3, one), d3z = _mm512_add_epi64(d3y, one);
  return {_mm512_permutex2var_pd(lo, r.d3, hi), _mm512_permutex2var_pd(lo, d3y, hi),
          _mm512_permutex2var_pd(lo, d3z, hi)};
}
inline __m512d rows1(const NearRows& r, const double* a, __m256i idx) {
  if (!r.near) return _mm512_i32gather_pd(idx, a, 8);
  return _mm512_permutexvar_pd(r.d1, _mm512_loadu_pd(a + r.base));
}

// 24 consecutive doubles (8 row-major 3-vectors) <-> three component vectors.
inline W3 load_aos(const double* p) {
  const __m512d a0 = _mm512_loadu_pd(p), a1 = _mm512_loadu_pd(p + 8), a2 = _mm512_loadu_pd(p + 16);
  const __m512i x1 = _mm512_setr_epi64(0, 3, 6, 9, 12, 15, 0, 0);
  const __m512i x2 = _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 10, 13);
  const __m512i y1 = _mm512_setr_epi64(1, 4, 7, 10, 13, 0, 0, 0);
  const __m512i y2 = _mm512_setr_epi64(0, 1, 2, 3, 4, 8, 11, 14);
  const __m512i z1 = _mm512_setr_epi64(2, 5, 8, 11, 14, 0, 0, 0);
  const __m512i z2 = _mm512_setr_epi64(0, 1, 2, 3, 4, 9, 12, 15);
  return {_mm512_permutex2var_pd(_mm512_permutex2var_pd(a0, x1, a1), x2, a2),
          _mm512_permutex2var_pd(_mm512_permutex2var_pd(a0, y1, a1), y2, a2),
          _mm512_permutex2var_pd(_mm512_permutex2var_pd(a0, z1, a1), z2, a2)};
}
inline void store_aos(double* p, W3 v) {
  const __m512i a0s = _mm512_setr_epi64(0, 8, 0, 1, 9, 0, 2, 10);
  const __m512i a0t = _mm512_setr_epi64(0, 1, 8, 3, 4, 9, 6, 7);
  const __m512i a1s = _mm512_setr_epi64(0, 3, 11, 0, 4, 12, 0, 5);
  const __m512i a1t = _mm512_setr_epi64(10, 1, 2, 11, 4, 5, 12, 7);
  const __m512i a2s = _mm512_setr_epi64(13, 0, 6, 14, 0, 7, 15, 0);
  const __m512i a2t = _mm512_setr_epi64(0, 13, 2, 3, 14, 5, 6, 15);
  _mm512_storeu_pd(p, _mm512_permutex2var_pd(_mm512_permutex2var_pd(v.x, a0s, v.y), a0t, v.z));
  _mm512_storeu_pd(p + 8, _mm512_permutex2var_pd(_mm512_permutex2var_pd(v.x, a1s, v.y), a1t, v.z));
  _mm512_storeu_pd(p + 16, _mm512_permutex2var_pd(_mm512_permutex2var_pd(v.x, a2s, v.y), a2t, v.z));
}

// Minimum image along one periodic axis, as Box::image (d > half and d < -half exclude
// each other, so both masks come from the unshifted difference).
inline __m512d image(__m512d d, double half, double len) {
  const __mmask8 hi = _mm512_cmp_pd_mask(d, set1(half), _CMP_GT_OQ);
  const __mmask8 lo = _mm512_cmp_pd_mask(d, set1(-half), _CMP_LT_OQ);
  d = _mm512_mask_sub_pd(d, hi, d, set1(len));
  return _mm512_mask_add_pd(d, lo, d, set1(len));
}

// dem::rotate_into_plane (kernels/contact/geometry.hpp) with turn = dot(spin, n) dt. Forced
// inline: GCC otherwise calls it, passing the vectors through memory.
[[gnu::always_inline]] inline W3 rotate_into_plane(W3 v, W3 n, __m512d turn) {
  const __m512d before = dot(v, v);
  const __mmask8 had = _mm512_cmp_pd_mask(before, _mm512_setzero_pd(), _CMP_GT_OQ);
  if (!had) return v;
  W3 q = sub(v, mul(dot(v, n), n));
  q = add(q, mul(turn, cross(n, q)));
  const __m512d after = dot(q, q);
  const __mmask8 pos = _mm512_cmp_pd_mask(after, _mm512_setzero_pd(), _CMP_GT_OQ);
  const W3 scaled = mul(_mm512_sqrt_pd(_mm512_div_pd(before, after)), q);
  return blend(had, v, blend(pos, q, scaled));
}

}  // namespace dem::simd
DEM_AVX512_WARNINGS_ON

#endif
