// CPU-only fast path of the pair kernel for the Burgers laws (BurgersLaw<E, F, B> of
// src/engine/ball_law.hpp: ComposedLaw with BurgersNormal<E, F> and BurgersShear): eight
// consecutive pairs per AVX-512 iteration. The physics is not spelled here: the film
// (film_advanced), the normal element (BurgersNormal::element_step), the Burgers shear
// element (burgers_advance), the bond-break tests and the Coulomb slip are the generic
// kernel's own functions, instantiated on the eight-lane type D8 (kernels/lane.hpp), so
// every result is bit-identical to the generic path (tests/unit/test_fast_paths.cpp). What
// is left here is the block's bookkeeping: loads, stores and lane masks. A block in which a bond
// forms or breaks (the only events with side effects beyond the pair's own arrays: the break
// log and the per-bond strength draw) writes nothing and is handed whole to the generic code,
// as are the last count % 8 pairs. Only for film exponent n = 1 (FilmParams::stiffening
// squares); other exponents take the generic kernel.
#pragma once

#include "kernels/contact/pair_block_avx512.hpp"

#ifdef DEM_HAVE_AVX512

#include "kernels/contact/composed_law.hpp"
#include "kernels/contact_set.hpp"
#include "kernels/simd_lane_avx512.hpp"

DEM_AVX512_WARNINGS_OFF
namespace dem {

template <class Law>
struct IsBurgersLaw : std::false_type {};
template <bool E, bool F, bool B>
struct IsBurgersLaw<ComposedLaw<BurgersNormal<E, F>, BurgersShear, B>> : std::true_type {};

template <bool E, bool F, bool B>
bool burgers_avx512_applies(const ComposedLaw<BurgersNormal<E, F>, BurgersShear, B>& law) {
  return !F || law.normal.film.creep_exponent == 1;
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
  const BurgersNormal<E, F> normal_law = law.normal;
  const auto normal_steps = normal_law.template steps<D8>();
  const BurgersStepOf<D8> shear_step = lanes_of<D8>(law.shear.step);
  const double mu = law.mu, removed_mu = law.bonds.removed_friction;
  // bonds.unbonded_shear = "frictional": a linear spring instead of the Burgers element at
  // every contact without an intact bond (BurgersShear::update_unbonded).
  const bool frictional = law.shear.frictional_ks > 0;
  const D8 frictional_ks_dt(law.shear.frictional_ks * dt);
  for_each_pair_block(exec, "pair_forces_burgers_avx512", count, balls.n, tail, [=](const int k0) {
    const __m512d zero = _mm512_setzero_pd();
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

    // BurgersNormal::update: the film, then the element.
    const D8 u0 = load(nu + k0);
    FilmStateOf<D8> film_now{};
    if constexpr (F)
      film_now = film_advanced(
          normal_law.film, FilmStateOf<D8>{load(film_t + k0), load(film_a + k0)}, -(D8(u) - u0));
    const BurgersElementOf<D8> normal = normal_law.element_step(
        normal_steps, D8(u), u0, D8(load(nf + k0)), D8(load(nuk + k0)), film_now.aspect_ratio);
    __m512d fn = normal.force.v, f_n = normal.f.v, uk_n = normal.uk.v;

    // BurgersShear::update: the element sees -u_s, du = -dt vs.
    const __m512d turn = mul(dot(g.spin, n), set1(dt));
    const W3 fs_in_plane = rotate_into_plane(load_aos(sf + 3 * k0), n, turn);
    const W3 uks_old = load_aos(suk + 3 * k0);
    W3 fs = fs_in_plane;
    W3 uks = rotate_into_plane(uks_old, n, turn);
    const W3 du_s = mul(set1(-dt), vs);
    const auto advance = [&](__m512d& f, __m512d& uk, __m512d du) {
      D8 f8 = f, uk8 = uk;
      burgers_advance(shear_step, D8(du), f8, uk8);
      f = f8.v, uk = uk8.v;
    };
    advance(fs.x, uks.x, du_s.x);
    advance(fs.y, uks.y, du_s.y);
    advance(fs.z, uks.z, du_s.z);
    // update_unbonded with the frictional spring: its Kelvin displacement is left as it was.
    const __mmask8 spring = frictional ? static_cast<__mmask8>(~bonded) : 0;
    if (spring) {
      fs = blend(spring, fs, frictional_spring(fs_in_plane, vs, frictional_ks_dt));
      uks = blend(spring, uks, uks_old);
    }
    const D8 ft2 = dot(fs, fs);  // |Fs|^2, for the bond's shear check and the slip

    if constexpr (B) {
      // A bonded lane that breaks hands the block to the generic code.
      const D8 pn = stored_strengths ? load(phi_n + k0) : fixed_phi_n;
      const D8 ps = stored_strengths ? load(phi_s + k0) : fixed_phi_s;
      if (on & bonded & (breaks_in_tension(D8(fn), pn) || breaks_in_shear(ft2, ps)).bits) {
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
    const D8 limit = mul(friction, fn);
    const __mmask8 slip = loose & slips(ft2, limit).bits;
    if (slip) fs = blend(slip, fs, mul(slip_factor(ft2, limit).v, fs));

    const W3 f = add(mul(fn, n), fs);
    store(rows.overlap + k0, u);
    store(nu + k0, blend(on, zero, u));
    if constexpr (F) {
      store(film_t + k0, blend(on, zero, film_now.half_thickness.v));
      store(film_a + k0, blend(on, zero, film_now.aspect_ratio.v));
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
