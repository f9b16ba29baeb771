// CPU-only fast path of kernels/integrate.hpp for scenes without clumps: eight consecutive
// balls per AVX-512 iteration. Each ball's pair sums are scalar loops in the generic kernel's
// order (its own pairs, then its reverse pairs, each ascending; scalar loads of contiguous
// rows cost less than masked gathers across eight balls), followed by its wall contacts (the
// generic kernel's own code, scalar: few balls touch a wall); then each lane performs the
// generic kernel's floating-point operations, so the results are bit-identical to the generic
// path (tests/unit/test_fast_paths.cpp) and independent of the thread count. The last n % 8
// balls take the generic code.
#pragma once

#include "kernels/simd_avx512.hpp"

#ifdef DEM_HAVE_AVX512

#include "kernels/box.hpp"
#include "kernels/contact_set.hpp"
#include "kernels/particles.hpp"
#include "kernels/schedule.hpp"

DEM_AVX512_WARNINGS_OFF
namespace dem {

// `step(b, disp2)` is the generic per-ball kernel (used for the tail); mp: MotionParams;
// `add_walls(b, x, v, w, r, m, f, moment)` subtracts ball b's wall contacts from f and moment.
template <class Exec, class Params, class Step, class Walls>
double integrate_avx512(const Exec& exec, const ParticleViews& p, const PairData& set,
                        const Box& box, const Params& mp, const Step& step, int nwalls,
                        const Walls& add_walls) {
  using namespace simd;
  const int n = p.n;
  const int blocks = n / 8;
  double* x = p.x.data();
  double* v = p.v.data();
  double* w = p.w.data();
  double* fo = p.f.data();
  double* mo = p.m.data();
  const double* x_ref = p.x_ref.data();
  const double* mass = p.mass.data();
  const double* inertia = p.inertia.data();
  const double dt = mp.dt, alpha = mp.alpha;
  const bool store_forces = mp.store_forces;
  double g[3], lo[3], hi[3], len[3], half[3], remap[3];
  int periodic[3];
  for (int a = 0; a < 3; ++a) {
    g[a] = mp.gravity[a];
    lo[a] = box.lo[a];
    len[a] = box.len[a];
    hi[a] = box.lo[a] + box.len[a];
    half[a] = Real(0.5) * box.len[a];
    remap[a] = mp.remap[a];
    periodic[a] = box.periodic[a];
  }
  return max_over_items(
      exec, "integrate_avx512", blocks + 1, steal_work(n), 16, [=](const int blk, double& disp2) {
        const int b0 = 8 * blk;
        if (blk == blocks) {
          for (int b = b0; b < n; ++b) step(b, disp2);
          return;
        }
        alignas(64) double fs[24], ms[24];
        for (int l = 0; l < 8; ++l) {
          const int b = b0 + l;
          const Real rb = p.radius(b);
          const BallPairSum sums = sum_pair_results(set, b, rb);
          V3 f = sums.f, m = sums.m;
          if (nwalls > 0)
            add_walls(b, load3(p.x, b), load3(p.v, b), load3(p.w, b), rb, p.mass(b), f, m);
          fs[3 * l] = f.x, fs[3 * l + 1] = f.y, fs[3 * l + 2] = f.z;
          ms[3 * l] = m.x, ms[3 * l + 1] = m.y, ms[3 * l + 2] = m.z;
        }
        W3 f = load_aos(fs);
        const W3 m = load_aos(ms);
        const __m512d zero = _mm512_setzero_pd();
        const __m512d mb = _mm512_loadu_pd(mass + b0);
        f = add(f, W3{mul(mb, set1(g[0])), mul(mb, set1(g[1])), mul(mb, set1(g[2]))});
        if (store_forces) {
          store_aos(fo + 3 * b0, f);
          store_aos(mo + 3 * b0, m);
        }
        const __m512d dtm = _mm512_div_pd(set1(dt), mb);
        const __m512d dti = _mm512_div_pd(set1(dt), _mm512_loadu_pd(inertia + b0));
        // damp(f, v): f - (alpha |f|) sign(v), with dabs and dsign as in kernels/math.hpp.
        const __m512d va = set1(alpha), one = set1(1.0), mone = set1(-1.0);
        auto damp = [&](__m512d fc, __m512d vc) {
          const __mmask8 neg = _mm512_cmp_pd_mask(fc, zero, _CMP_LT_OQ);
          const __m512d af = _mm512_mask_sub_pd(fc, neg, zero, fc);
          const __mmask8 gt = _mm512_cmp_pd_mask(vc, zero, _CMP_GT_OQ);
          const __mmask8 lt = _mm512_cmp_pd_mask(vc, zero, _CMP_LT_OQ);
          const __m512d s = _mm512_mask_blend_pd(gt, _mm512_mask_blend_pd(lt, zero, mone), one);
          return sub(fc, mul(mul(va, af), s));
        };
        W3 vb = load_aos(v + 3 * b0), wb = load_aos(w + 3 * b0);
        vb = add(vb, mul(dtm, W3{damp(f.x, vb.x), damp(f.y, vb.y), damp(f.z, vb.z)}));
        wb = add(wb, mul(dti, W3{damp(m.x, wb.x), damp(m.y, wb.y), damp(m.z, wb.z)}));
        store_aos(v + 3 * b0, vb);
        store_aos(w + 3 * b0, wb);
        const W3 xb = load_aos(x + 3 * b0);
        W3 xn = add(xb, mul(set1(dt), vb));
        auto affine = [&](__m512d c, int a) {
          return add(set1(lo[a]), mul(sub(c, set1(lo[a])), set1(remap[a])));
        };
        xn = W3{affine(xn.x, 0), affine(xn.y, 1), affine(xn.z, 2)};
        auto wrap = [&](__m512d c, int a) {
          if (!periodic[a]) return c;
          const __mmask8 above = _mm512_cmp_pd_mask(c, set1(hi[a]), _CMP_GE_OQ);
          const __mmask8 below = _mm512_cmp_pd_mask(c, set1(lo[a]), _CMP_LT_OQ);
          const __m512d up = _mm512_mask_sub_pd(c, above, c, set1(len[a]));
          return _mm512_mask_add_pd(up, below, c, set1(len[a]));
        };
        store_aos(x + 3 * b0, W3{wrap(xn.x, 0), wrap(xn.y, 1), wrap(xn.z, 2)});
        W3 d = sub(xn, load_aos(x_ref + 3 * b0));
        if (periodic[0]) d.x = image(d.x, half[0], len[0]);
        if (periodic[1]) d.y = image(d.y, half[1], len[1]);
        if (periodic[2]) d.z = image(d.z, half[2], len[2]);
        alignas(64) double d2[8];
        _mm512_store_pd(d2, dot(d, d));
        for (int l = 0; l < 8; ++l)
          if (d2[l] > disp2) disp2 = d2[l];
      });
}

}  // namespace dem
DEM_AVX512_WARNINGS_ON

#endif
