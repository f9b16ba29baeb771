// CPU-only fast path of the pair kernel for the Burgers laws (BurgersLaw<E, F, B> of
// src/engine/ball_law.hpp: ComposedLaw with BurgersNormal<E, F> and BurgersShear): eight
// consecutive pairs per AVX-512 iteration. Lane by lane it performs the floating-point
// operations of the generic kernel (PairKernel with ComposedLaw::force, SPEC 5.3-5.5) in the
// same order with no fused multiply-add, so every result is bit-identical to the generic path
// (tests/unit/test_fast_paths.cpp); branches become lane masks. A block in which a bond
// forms or breaks (the only events with side effects beyond the pair's own arrays: the break
// log and the per-bond strength draw) writes nothing and is handed whole to the generic code,
// as are the last count % 8 pairs. Only for film exponent n = 1 (FilmParams::stiffening
// squares); other exponents take the generic kernel.
#pragma once

#include "kernels/contact/pair_block_avx512.hpp"

#ifdef DEM_HAVE_AVX512

#include "kernels/contact/composed_law.hpp"
#include "kernels/contact_set.hpp"

DEM_AVX512_WARNINGS_OFF
namespace dem {

template <class Law>
struct IsBurgersLaw : std::false_type {};
template <bool E, bool F, bool B>
struct IsBurgersLaw<ComposedLaw<BurgersNormal<E, F>, BurgersShear, B>> : std::true_type {};

template <bool E, bool F, bool B>
bool burgers_avx512_applies(const ComposedLaw<BurgersNormal<E, F>, BurgersShear, B>& law) {
  // The frictional shear of unbonded contacts (bonds.unbonded_shear) has no fast path.
  return (!F || law.normal.film.creep_exponent == 1) && law.shear.frictional_ks <= 0;
}

namespace simd {

// The predicate is a template argument: the instruction takes it as an immediate, which an
// unoptimised build cannot fold from a function argument.
template <int Pred>
inline __mmask8 cmp(__m512d a, __m512d b) {
  return _mm512_cmp_pd_mask(a, b, Pred);
}
inline __m512d blend(__mmask8 m, __m512d a, __m512d b) { return _mm512_mask_blend_pd(m, a, b); }
inline __m512d div(__m512d a, __m512d b) { return _mm512_div_pd(a, b); }
inline __m512d load(const double* p) { return _mm512_loadu_pd(p); }
inline void store(double* p, __m512d a) { _mm512_storeu_pd(p, a); }

// BurgersStep broadcast to eight lanes.
struct WideStep {
  __m512d inv_c, d, kelvin_mix, b_over_a, h_over_a;
  explicit WideStep(const BurgersStep& s)
      : inv_c(set1(s.inv_c)),
        d(set1(s.d)),
        kelvin_mix(set1(s.kelvin_mix)),
        b_over_a(set1(s.b_over_a)),
        h_over_a(set1(s.h_over_a)) {}
  WideStep() = default;
};

// burgers_advance: f' = (du + (1 - B/A) uk - D f) / C, uk' = B/A uk + dt/(2 Ck A) (f' + f).
inline void advance(const WideStep& s, __m512d du, __m512d& f, __m512d& uk) {
  const __m512d f_new = mul(sub(add(du, mul(s.kelvin_mix, uk)), mul(s.d, f)), s.inv_c);
  uk = add(mul(s.b_over_a, uk), mul(s.h_over_a, add(f_new, f)));
  f = f_new;
}

// pow_three_halves: x sqrt(x).
inline __m512d three_halves(__m512d x) { return mul(x, _mm512_sqrt_pd(x)); }

}  // namespace simd

template <class Exec, bool E, bool F, bool B, class Tail>
void burgers_pair_forces_avx512(
    const Exec& exec, const ComposedLaw<BurgersNormal<E, F>, BurgersShear, B>& law,
    const ParticleViews& p,
    const ContactSet<ComposedLaw<BurgersNormal<E, F>, BurgersShear, B>>& set, const Box& box,
    Real dt, const Tail& tail) {
  using namespace simd;
  const int count = set.pairs.count;
  const BallRows balls(p, box);
  const PairRows rows(set);
  const auto& h = set.history;
  double* nf = h.n.f.data();
  double* nuk = h.n.uk.data();
  double* nu = h.n.u_prev.data();
  double* film_t = F ? h.n.film.half_thickness.data() : nullptr;
  double* film_a = F ? h.n.film.aspect_ratio.data() : nullptr;
  double* sf = h.s.f.data();
  double* suk = h.s.uk.data();
  const int* bond = B ? h.b.state.data() : nullptr;
  // Fixed strengths are not stored (BondHistory): the law's, broadcast.
  const bool stored_strengths = B && h.b.stores_strengths();
  const double* phi_n = stored_strengths ? h.b.phi_n.data() : nullptr;
  const double* phi_s = stored_strengths ? h.b.phi_s.data() : nullptr;
  const __m512d fixed_phi_n = set1(law.bonds.strength.normal_mean),
                fixed_phi_s = set1(law.bonds.strength.shear_mean);
  const bool bond_new = B && law.bonds.bond_new_contacts;
  const WideStep compression(law.normal.compression_step), tension(law.normal.tension_step),
      shear(law.shear.step);
  const double ec = law.normal.ec, mu = law.mu, removed_mu = law.bonds.removed_friction;
  const FilmParams film = law.normal.film;
  for_each_pair_block(exec, "pair_forces_burgers_avx512", count, balls.n, tail, [=](const int k0) {
    const __m512d zero = _mm512_setzero_pd(), one = set1(1.0);
    const PairBlock pb = pair_block(rows.first, rows.second, k0, balls.n);
    const PairSeparation sep = pair_separation(pb, balls);
    const __m512d u = sep.u;
    __m512i state = _mm512_setzero_si512();
    __mmask8 bonded = 0;
    if constexpr (B) {
      state =
          _mm512_cvtepi32_epi64(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(bond + k0)));
      bonded = _mm512_cmpeq_epi64_mask(state, _mm512_set1_epi64(kBonded));
    }
    // engaged (U > 0 or bonded) and !(dist <= 0); the rest are released.
    const __mmask8 pos_u = cmp<_CMP_GT_OQ>(u, zero);
    const __mmask8 on = (pos_u | bonded) & cmp<_CMP_NLE_UQ>(sep.dist, zero);
    if (bond_new && (on & pos_u & _mm512_cmpeq_epi64_mask(state, _mm512_set1_epi64(kUnbonded)))) {
      for (int k = k0; k < k0 + 8; ++k) tail(k);  // a bond forms
      return;
    }
    const W3 z3 = zero3();
    if (!on) {
      store(rows.overlap + k0, u);
      store(nf + k0, zero), store(nuk + k0, zero), store(nu + k0, zero);
      if constexpr (F) store(film_t + k0, zero), store(film_a + k0, zero);
      store_aos(sf + 3 * k0, z3), store_aos(suk + 3 * k0, z3);
      store_aos(rows.force + 3 * k0, z3), store_aos(rows.torque + 3 * k0, z3);
      return;
    }
    const PairKinematics g = pair_kinematics(pb, sep, balls);
    const W3 n = g.n;
    const W3 vs = sub(g.vrel, mul(dot(g.vrel, n), n));

    // BurgersNormal::update.
    const __m512d u0 = load(nu + k0);
    __m512d film_t_new = zero, film_a_new = zero, scale = one;
    if constexpr (F) {
      // film_advance with dU = -(U - U0); a film not formed yet (A = 0) forms.
      const __m512d a = load(film_a + k0), t = load(film_t + k0);
      const __m512d du_film = _mm512_xor_pd(sub(u, u0), set1(-0.0));
      const __m512d t_new = add(t, mul(set1(0.5), du_film));
      const __mmask8 fresh = cmp<_CMP_EQ_OQ>(a, zero);
      const __mmask8 shut = cmp<_CMP_LE_OQ>(t_new, zero);
      const __mmask8 open = cmp<_CMP_GT_OQ>(a, zero);
      const __m512d a_open = mul(a, three_halves(div(t, t_new)));
      const __m512d a_reopen =
          mul(set1(film.aspect_ratio), three_halves(div(set1(film.half_thickness), t_new)));
      film_a_new = blend(open, a_reopen, a_open);
      film_a_new = blend(shut, film_a_new, set1(-1.0));
      film_a_new = blend(fresh, film_a_new, set1(film.aspect_ratio));
      film_t_new = blend(fresh, t_new, set1(film.half_thickness));
      // tension_scale: A <= 0 ? 1 : film_scale(A), stiffening (A/A0)^2 + 1 for n = 1.
      const __m512d r = div(film_a_new, set1(film.a0));
      const __m512d film_factor = div(add(mul(r, r), one), set1(film.initial_factor));
      scale = blend(cmp<_CMP_LE_OQ>(film_a_new, zero), film_factor, one);
    }
    const __m512d f_old = load(nf + k0), uk_old = load(nuk + k0);
    // U0 <= 0 and U0 > 0 (not complements: a NaN is neither, as in the generic code).
    const __mmask8 u0_le = cmp<_CMP_LE_OQ>(u0, zero), u0_gt = cmp<_CMP_GT_OQ>(u0, zero);
    // Compression (U > 0): the element starts relaxed when the contact enters this side.
    __m512d f_c = blend(u0_le, f_old, zero);
    __m512d uk_c = blend(u0_le, uk_old, zero);
    __m512d fn_c;
    if constexpr (E) {
      fn_c = mul(set1(ec), u);
      f_c = uk_c = zero;
    } else {
      const __m512d du = sub(u, blend(u0_gt, zero, u0));
      advance(compression, du, f_c, uk_c);
      fn_c = f_c;
    }
    // Tension (U <= 0): the tensile set scaled by the film factor (scaled_step).
    __m512d f_t = blend(u0_gt, f_old, zero);
    __m512d uk_t = blend(u0_gt, uk_old, zero);
    {
      const __m512d du = sub(u, blend(cmp<_CMP_LT_OQ>(u0, zero), zero, u0));
      WideStep s = tension;
      if constexpr (F) {
        const __m512d inv = div(one, scale);
        s.inv_c = mul(s.inv_c, scale);
        s.d = mul(s.d, inv);
        s.h_over_a = mul(s.h_over_a, inv);
      }
      advance(s, du, f_t, uk_t);
    }
    __m512d fn = blend(pos_u, f_t, fn_c);
    __m512d f_n = blend(pos_u, f_t, f_c), uk_n = blend(pos_u, uk_t, uk_c);

    // BurgersShear::update: the element sees -u_s, du = -dt vs.
    const __m512d turn = mul(dot(g.spin, n), set1(dt));
    W3 fs = rotate_into_plane(load_aos(sf + 3 * k0), n, turn);
    W3 uks = rotate_into_plane(load_aos(suk + 3 * k0), n, turn);
    const W3 du_s = mul(set1(-dt), vs);
    advance(shear, du_s.x, fs.x, uks.x);
    advance(shear, du_s.y, fs.y, uks.y);
    advance(shear, du_s.z, fs.z, uks.z);
    const __m512d ft2 = dot(fs, fs);  // |Fs|^2, for the bond's shear check and the slip

    if constexpr (B) {
      // A bonded lane that breaks hands the block to the generic code.
      const __m512d pn = stored_strengths ? load(phi_n + k0) : fixed_phi_n;
      const __m512d ps = stored_strengths ? load(phi_s + k0) : fixed_phi_s;
      const __mmask8 tensile =
          cmp<_CMP_LT_OQ>(fn, zero) & cmp<_CMP_GE_OQ>(_mm512_xor_pd(fn, set1(-0.0)), pn);
      const __mmask8 sheared = cmp<_CMP_LE_OQ>(ps, zero) | cmp<_CMP_GE_OQ>(ft2, mul(ps, ps));
      if (on & bonded & (tensile | sheared)) {
        for (int k = k0; k < k0 + 8; ++k) tail(k);
        return;
      }
    }
    // Unbonded: no tension (the element relaxes), then Coulomb slip at friction * fn.
    const __mmask8 loose = on & static_cast<__mmask8>(~bonded);
    const __mmask8 pull = loose & cmp<_CMP_LT_OQ>(fn, zero);
    f_n = blend(pull, f_n, zero);
    uk_n = blend(pull, uk_n, zero);
    fn = blend(pull, fn, zero);
    __m512d friction = set1(mu);
    if constexpr (B)
      friction = _mm512_mask_blend_pd(_mm512_cmpeq_epi64_mask(state, _mm512_set1_epi64(kRemoved)),
                                      friction, set1(removed_mu));
    const __m512d limit = mul(friction, fn);
    const __mmask8 slip = loose & cmp<_CMP_GT_OQ>(ft2, mul(limit, limit));
    if (slip) fs = blend(slip, fs, mul(div(limit, _mm512_sqrt_pd(ft2)), fs));

    const W3 f = add(mul(fn, n), fs);
    store(rows.overlap + k0, u);
    store(nu + k0, blend(on, zero, u));
    if constexpr (F) {
      store(film_t + k0, blend(on, zero, film_t_new));
      store(film_a + k0, blend(on, zero, film_a_new));
    }
    store(nf + k0, blend(on, zero, f_n));
    store(nuk + k0, blend(on, zero, uk_n));
    store_aos(sf + 3 * k0, blend(on, z3, fs));
    store_aos(suk + 3 * k0, blend(on, z3, uks));
    store_aos(rows.force + 3 * k0, blend(on, z3, f));
    store_aos(rows.torque + 3 * k0, blend(on, z3, cross(n, f)));
  });
}

}  // namespace dem
DEM_AVX512_WARNINGS_ON

#endif
