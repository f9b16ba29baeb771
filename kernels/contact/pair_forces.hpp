// Force-displacement law at every ball-ball pair (SPEC 3, step 2), written once for any
// contact-law policy. Every pair is independent: it stores the force on its second ball
// and n x F, from which each ball's gather (kernels/integrate.hpp) forms its moment, summing
// its pairs in a fixed order. No atomics, so the sums do not depend on the thread count.
#pragma once

#include <type_traits>

#include "kernels/box.hpp"
#include "kernels/contact/burgers_avx512.hpp"
#include "kernels/contact/geometry.hpp"
#include "kernels/contact/linear_avx512.hpp"
#include "kernels/contact_set.hpp"
#include "kernels/particles.hpp"
#include "kernels/schedule.hpp"

namespace dem {

// The law at pair k of first ball i (its state loaded by the caller).
template <class Law>
struct PairKernel {
  Law law;
  ParticleViews p;
  Vec3View force, torque;
  RealView overlap;
  typename Law::History hist;
  IntView second;
  Box box;
  Real dt;
  bool use_mass;

  KOKKOS_FORCEINLINE_FUNCTION void operator()(int i, int k, V3 xi, V3 vi, V3 wi, Real ri,
                                              Real mi) const {
    const int j = second(k);
    const V3 d = box.delta(xi, load3(p.x, j));
    const Real dist = norm(d);
    const Real rj = p.radius(j);
    const Real u = ri + rj - dist;
    overlap(k) = u;
    if (!law.engaged(hist, k, u) || dist <= 0) {
      Law::release(hist, k);
      store3(force, k, V3{0, 0, 0});
      store3(torque, k, V3{0, 0, 0});
      return;
    }
    ContactGeometry g;
    g.n = (Real(1) / dist) * d;
    g.overlap = u;
    g.li = ri - Real(0.5) * u;
    g.lj = rj - Real(0.5) * u;
    const V3 wj = load3(p.w, j);
    g.vrel = contact_point_velocity(vi, wi, g.li, load3(p.v, j), wj, g.lj, g.n);
    g.spin = Real(0.5) * (wi + wj);
    g.point = xi + g.li * g.n;
    g.gi = p.gid(i);
    g.gj = p.gid(j);
    g.m_eff = 0;
    if (use_mass) {
      const Real mj = p.mass(j);
      g.m_eff = mi * mj / (mi + mj);
    }
    const V3 f = law.force(hist, k, g, dt);
    store3(force, k, f);
    store3(torque, k, cross(g.n, f));  // the moments, -l n x f, in sum_pair_results
  }
};

template <class Law>
PairKernel<Law> make_pair_kernel(const Law& law, const ParticleViews& p, const ContactSet<Law>& set,
                                 const Box& box, Real dt) {
  return {law,
          p,
          set.results.force,
          set.results.torque,
          set.results.overlap,
          set.history,
          set.pairs.second,
          box,
          dt,
          law.uses_mass()};
}

template <class Exec, class Law>
void compute_pair_forces(const Exec& exec, const Law& law, const ParticleViews& p,
                         const ContactSet<Law>& set, const Box& box, Real dt) {
  const PairKernel<Law> pk = make_pair_kernel(law, p, set, box, dt);
  if (set.pairs.count == 0) return;
#ifdef DEM_HAVE_AVX512
  auto first_ball = set.pairs.first;
  const auto generic_pair = [=](int k) {
    const int i = first_ball(k);
    pk(i, k, load3(p.x, i), load3(p.v, i), load3(p.w, i), p.radius(i), p.mass(i));
  };
  if constexpr (std::is_same_v<Law, LinearLaw>) {
    linear_pair_forces_avx512(exec, law, p, set, box, dt, generic_pair);
    return;
  } else if constexpr (IsBurgersLaw<Law>::value) {
    if (burgers_avx512_applies(law)) {
      burgers_pair_forces_avx512(exec, law, p, set, box, dt, generic_pair);
      return;
    }
  }
#endif
  // One work item per pair, not per ball: the half list gives balls unequal pair counts
  // (a periodic box puts the wrap-around pairs on the low indices), so splitting the balls
  // evenly left one thread waiting for the other at every step. The first ball's state is
  // reloaded per pair, from cache: consecutive pairs share it.
  auto first = set.pairs.first;
  for_items(
      exec, "pair_forces", set.pairs.count, steal_work(p.n), 256, KOKKOS_LAMBDA(const int k) {
        const int i = first(k);
        pk(i, k, load3(p.x, i), load3(p.v, i), load3(p.w, i), p.radius(i), p.mass(i));
      });
}

}  // namespace dem
