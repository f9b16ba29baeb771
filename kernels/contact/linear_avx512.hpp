// CPU-only fast path of the pair kernel for the linear law: eight consecutive pairs per
// AVX-512 iteration. It performs, lane by lane, exactly the floating-point operations of the
// generic kernel (kernels/contact/pair_forces.hpp with LinearLaw::force) in the same order,
// with no fused multiply-add, so every per-pair result is bit-identical to the generic path:
// the pairs are independent, so neither the vector width nor the thread split changes a
// result. Branches become lane masks. The last count % 8 pairs take the generic code.
#pragma once

#include "kernels/contact/pair_block_avx512.hpp"

#ifdef DEM_HAVE_AVX512

#include "kernels/contact/linear.hpp"
#include "kernels/contact_set.hpp"

DEM_AVX512_WARNINGS_OFF
namespace dem {

// All pairs of `set`: blocks of eight, then `tail(k)` (the generic per-pair code) for the
// last count % 8 pairs.
template <class Exec, class Tail>
void linear_pair_forces_avx512(const Exec& exec, const LinearLaw& law, const ParticleViews& p,
                               const ContactSet<LinearLaw>& set, const Box& box, Real dt,
                               const Tail& tail) {
  const int count = set.pairs.count;
  using namespace simd;
  const BallRows balls(p, box);
  const PairRows rows(set);
  double* shear = set.history.shear.data();
  const bool use_mass = law.uses_mass();
  const bool shear_dashpot = law.ks > 0;
  const bool keep_elastic = !(law.zeta_s <= 0);
  // Loop invariants, computed exactly as LinearLaw::force computes them per call.
  const double ksdt = law.ks * dt;
  const double cn = 2 * law.zeta_n * dsqrt(law.kn);
  const double cs = 2 * law.zeta_s * dsqrt(law.ks);
  const double kn = law.kn, mu = law.mu;
  for_each_pair_block(exec, "pair_forces_linear_avx512", count, balls.n, tail, [=](const int k0) {
    const PairBlock pb = pair_block(rows.first, rows.second, k0, balls.n);
    const PairSeparation sep = pair_separation(pb, balls);
    const __m512d u = sep.u;
    _mm512_storeu_pd(rows.overlap + k0, u);
    // Generic kernel: skip unless U > 0 and !(dist <= 0).
    const __mmask8 on = _mm512_cmp_pd_mask(u, _mm512_setzero_pd(), _CMP_GT_OQ) &
                        _mm512_cmp_pd_mask(sep.dist, _mm512_setzero_pd(), _CMP_NLE_UQ);
    double* const sh = shear + 3 * k0;
    if (!on) {
      const W3 z = zero3();
      store_aos(sh, z);
      store_aos(rows.force + 3 * k0, z);
      store_aos(rows.torque + 3 * k0, z);
      return;
    }
    const PairKinematics g = pair_kinematics(pb, sep, balls);
    const W3 n = g.n, vrel = g.vrel;
    // LinearLaw::force.
    const W3 s0 = load_aos(sh);
    W3 fs = rotate_into_plane(s0, n, mul(dot(g.spin, n), set1(dt)));
    const __m512d vn = dot(vrel, n);
    const W3 vs = sub(vrel, mul(vn, n));
    fs = sub(fs, mul(set1(ksdt), vs));
    __m512d fn = mul(set1(kn), u);
    W3 ft = fs;
    if (use_mass) {
      const __m512d mi = rows1(pb.ir, balls.mass, pb.vi);
      const __m512d mj = _mm512_i32gather_pd(pb.vj, balls.mass, 8);
      const __m512d m_eff = _mm512_div_pd(mul(mi, mj), add(mi, mj));
      const __m512d root_m = _mm512_sqrt_pd(m_eff);
      // LinearLaw::normal_velocity_now, operation for operation.
      const __m512d c = mul(set1(cn), root_m);
      const __m512d h = _mm512_div_pd(set1(0.5 * dt), m_eff);
      const __m512d vn_now = _mm512_div_pd(add(vn, mul(h, fn)), add(set1(1.0), mul(h, c)));
      fn = sub(fn, mul(c, vn_now));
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
    store_aos(rows.force + 3 * k0, blend(on, z, f));
    store_aos(rows.torque + 3 * k0, blend(on, z, cross(n, f)));
  });
}

}  // namespace dem
DEM_AVX512_WARNINGS_ON

#endif
