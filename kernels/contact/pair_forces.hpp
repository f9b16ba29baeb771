// Force-displacement law at every ball-ball pair (SPEC 3, step 2), written once for any
// contact-law policy. Results go to per-pair arrays; balls gather them in a fixed order.
#pragma once

#include "kernels/box.hpp"
#include "kernels/contact/geometry.hpp"
#include "kernels/contact_set.hpp"
#include "kernels/particles.hpp"

namespace dem {

template <class Exec, class Law>
void compute_pair_forces(const Exec& exec, const Law& law, const ParticleViews& p,
                         const ContactSet<Law>& set, const Box& box, Real dt) {
  auto first = set.pairs.first;
  auto second = set.pairs.second;
  auto force = set.results.force;
  auto torque = set.results.torque;
  auto overlap = set.results.overlap;
  auto hist = set.history;
  Kokkos::parallel_for(
      "pair_forces", Kokkos::RangePolicy<Exec>(exec, 0, set.pairs.count),
      KOKKOS_LAMBDA(const int k) {
        const int i = first(k);
        const int j = second(k);
        const V3 d = box.delta(load3(p.x, i), load3(p.x, j));
        const Real dist = norm(d);
        const Real ri = p.radius(i), rj = p.radius(j);
        const Real u = ri + rj - dist;
        overlap(k) = u;
        if (!law.engaged(hist, k, u) || dist <= 0) {
          Law::reset(hist, k);
          store3(force, k, V3{0, 0, 0});
          store3(torque, k, V3{0, 0, 0});
          return;
        }
        ContactGeometry g;
        g.n = (Real(1) / dist) * d;
        g.overlap = u;
        g.li = ri - Real(0.5) * u;
        g.lj = rj - Real(0.5) * u;
        const V3 wi = load3(p.w, i), wj = load3(p.w, j);
        g.vrel = contact_point_velocity(load3(p.v, i), wi, g.li, load3(p.v, j), wj, g.lj, g.n);
        g.spin = Real(0.5) * (wi + wj);
        const Real mi = p.mass(i), mj = p.mass(j);
        g.m_eff = mi * mj / (mi + mj);
        const V3 f = law.force(hist, k, g, dt);
        store3(force, k, f);
        store3(torque, k, cross(g.n, f));
      });
}

}  // namespace dem
