// CPU-only fast path of the pair kernel for the linear law: eight consecutive pairs per
// AVX-512 iteration. It performs, lane by lane, exactly the floating-point operations of the
// generic kernel (kernels/contact/pair_forces.hpp with LinearLaw::force) in the same order,
// with no fused multiply-add, so every per-pair result is bit-identical to the generic path:
// the pairs are independent, so neither the vector width nor the thread split changes a
// result. Branches become lane masks. The last count % 8 pairs take the generic code.
#pragma once

#if defined(__AVX512F__) && defined(__AVX512DQ__) && !defined(DEM_SINGLE_PRECISION) && \
    !defined(DEM_NO_SIMD)
#define DEM_HAVE_LINEAR_AVX512 1

#include <immintrin.h>

#include "kernels/box.hpp"
#include "kernels/contact/linear.hpp"
#include "kernels/contact_set.hpp"
#include "kernels/particles.hpp"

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

}  // namespace dem::simd

namespace dem {

// All pairs of `set`: blocks of eight, then `tail(k)` (the generic per-pair code) for the
// last count % 8 pairs.
template <class Exec, class Tail>
void linear_pair_forces_avx512(const Exec& exec, const LinearLaw& law, const ParticleViews& p,
                               const ContactSet<LinearLaw>& set, const Box& box, Real dt,
                               const Tail& tail) {
  const int count = set.pairs.count;
  const int n = p.n;
  const int blocks = count / 8;
  using namespace simd;
  const double* x = p.x.data();
  const double* v = p.v.data();
  const double* w = p.w.data();
  const double* rad = p.radius.data();
  const double* mass = p.mass.data();
  const int* first = set.pairs.first.data();
  const int* second = set.pairs.second.data();
  double* force = set.results.force.data();
  double* torque = set.results.torque.data();
  double* overlap = set.results.overlap.data();
  double* shear = set.history.shear.data();
  const bool use_mass = law.uses_mass();
  const bool shear_dashpot = law.ks > 0;
  const bool keep_elastic = !(law.zeta_s <= 0);
  // Loop invariants, computed exactly as LinearLaw::force computes them per call.
  const double ksdt = law.ks * dt;
  const double cn = 2 * law.zeta_n * dsqrt(law.kn);
  const double cs = 2 * law.zeta_s * dsqrt(law.ks);
  const double kn = law.kn, mu = law.mu;
  double half[3], len[3];
  int periodic[3];
  for (int a = 0; a < 3; ++a) {
    periodic[a] = box.periodic[a];
    half[a] = Real(0.5) * box.len[a];
    len[a] = box.len[a];
  }
  Kokkos::parallel_for(
      "pair_forces_linear_avx512", Kokkos::RangePolicy<Exec>(exec, 0, blocks + 1),
      [=](const int blk) {
        const int k0 = 8 * blk;
        if (blk == blocks) {
          for (int k = k0; k < count; ++k) tail(k);
          return;
        }
        const __m256i vi = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(first + k0));
        const __m256i vj = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(second + k0));
        const __m256i i3 = _mm256_add_epi32(_mm256_add_epi32(vi, vi), vi);
        const __m256i j3 = _mm256_add_epi32(_mm256_add_epi32(vj, vj), vj);
        const NearRows ir = near_rows(first, k0, n, vi);
        const W3 xi = rows3(ir, x, i3), xj = gather3(x, j3);
        W3 d = sub(xj, xi);
        if (periodic[0]) d.x = image(d.x, half[0], len[0]);
        if (periodic[1]) d.y = image(d.y, half[1], len[1]);
        if (periodic[2]) d.z = image(d.z, half[2], len[2]);
        const __m512d dist = _mm512_sqrt_pd(dot(d, d));
        const __m512d ri = rows1(ir, rad, vi);
        const __m512d rj = _mm512_i32gather_pd(vj, rad, 8);
        const __m512d u = sub(add(ri, rj), dist);
        _mm512_storeu_pd(overlap + k0, u);
        // Generic kernel: skip unless U > 0 and !(dist <= 0).
        const __mmask8 on = _mm512_cmp_pd_mask(u, _mm512_setzero_pd(), _CMP_GT_OQ) &
                            _mm512_cmp_pd_mask(dist, _mm512_setzero_pd(), _CMP_NLE_UQ);
        double* const sh = shear + 3 * k0;
        if (!on) {
          const W3 z = zero3();
          store_aos(sh, z);
          store_aos(force + 3 * k0, z);
          store_aos(torque + 3 * k0, z);
          return;
        }
        // Geometry (ContactGeometry as the generic kernel fills it).
        const W3 n = mul(_mm512_div_pd(set1(1.0), dist), d);
        const __m512d hu = mul(set1(0.5), u);
        const __m512d li = sub(ri, hu), lj = sub(rj, hu);
        const W3 wi = rows3(ir, w, i3), wj = gather3(w, j3);
        const W3 vvi = rows3(ir, v, i3), vvj = gather3(v, j3);
        const W3 vrel = sub(sub(vvj, vvi), cross(add(mul(li, wi), mul(lj, wj)), n));
        const W3 spin = mul(set1(0.5), add(wi, wj));
        // LinearLaw::force.
        const W3 s0 = load_aos(sh);
        W3 fs = s0;
        const __m512d before = dot(s0, s0);
        const __mmask8 had = _mm512_cmp_pd_mask(before, _mm512_setzero_pd(), _CMP_GT_OQ);
        if (had) {
          W3 q = sub(s0, mul(dot(s0, n), n));
          q = add(q, mul(mul(dot(spin, n), set1(dt)), cross(n, q)));
          const __m512d after = dot(q, q);
          const __mmask8 pos = _mm512_cmp_pd_mask(after, _mm512_setzero_pd(), _CMP_GT_OQ);
          const W3 scaled = mul(_mm512_sqrt_pd(_mm512_div_pd(before, after)), q);
          fs = blend(had, s0, blend(pos, q, scaled));
        }
        const __m512d vn = dot(vrel, n);
        const W3 vs = sub(vrel, mul(vn, n));
        fs = sub(fs, mul(set1(ksdt), vs));
        __m512d fn = mul(set1(kn), u);
        W3 ft = fs;
        if (use_mass) {
          const __m512d mi = rows1(ir, mass, vi);
          const __m512d mj = _mm512_i32gather_pd(vj, mass, 8);
          const __m512d root_m = _mm512_sqrt_pd(_mm512_div_pd(mul(mi, mj), add(mi, mj)));
          fn = sub(fn, mul(mul(set1(cn), root_m), vn));
          if (shear_dashpot) ft = sub(fs, mul(mul(set1(cs), root_m), vs));
        }
        // dabs: x < 0 ? -x : x (keeps -0, unlike a sign-bit clear).
        const __mmask8 neg = _mm512_cmp_pd_mask(fn, _mm512_setzero_pd(), _CMP_LT_OQ);
        const __m512d limit = mul(set1(mu), _mm512_mask_sub_pd(fn, neg, _mm512_setzero_pd(), fn));
        const __m512d ft2 = dot(ft, ft);
        const __mmask8 slip = _mm512_cmp_pd_mask(ft2, mul(limit, limit), _CMP_GT_OQ);
        if (slip & on) {
          const __mmask8 nz = _mm512_cmp_pd_mask(ft2, _mm512_setzero_pd(), _CMP_GT_OQ);
          const __m512d scale =
              _mm512_maskz_div_pd(nz, limit, _mm512_sqrt_pd(ft2));  // ft2 > 0 ? .. : 0
          const W3 viscous = sub(ft, fs);
          const W3 ft_s = mul(scale, ft);
          const W3 fs_s = keep_elastic ? sub(ft_s, viscous) : ft_s;
          ft = blend(slip, ft, ft_s);
          fs = blend(slip, fs, fs_s);
        }
        const W3 f = add(mul(fn, n), ft);
        const W3 z = zero3();
        store_aos(sh, blend(on, z, fs));
        store_aos(force + 3 * k0, blend(on, z, f));
        store_aos(torque + 3 * k0, blend(on, z, cross(n, f)));
      });
}

}  // namespace dem

#endif
