// Force-displacement law at every ball-ball pair (SPEC 3, step 2), written once for any
// contact-law policy. One thread per first ball walks its pairs (sorted by the second
// ball): it sums its own force and moment in registers, in pair order, and stores the
// force and moment on each second ball for that ball's gather (kernels/integrate.hpp).
// No atomics, so the sums do not depend on the thread count.
#pragma once

#include "kernels/box.hpp"
#include "kernels/contact/geometry.hpp"
#include "kernels/contact_set.hpp"
#include "kernels/particles.hpp"

namespace dem {

template <class Exec, class Law>
void compute_pair_forces(const Exec& exec, const Law& law, const ParticleViews& p,
                         const ContactSet<Law>& set, const Box& box, Real dt) {
  auto offset = set.pairs.offset;
  auto second = set.pairs.second;
  auto force = set.results.force;
  auto moment = set.results.moment;
  auto overlap = set.results.overlap;
  auto hist = set.history;
  const bool use_mass = law.uses_mass();
  const bool have_pairs = set.pairs.count > 0;
  Kokkos::parallel_for(
      "pair_forces", Kokkos::RangePolicy<Exec>(exec, 0, p.n), KOKKOS_LAMBDA(const int i) {
        V3 fi{0, 0, 0}, mom_i{0, 0, 0};
        const int end = have_pairs ? offset(i + 1) : 0;
        const V3 xi = load3(p.x, i), vi = load3(p.v, i), wi = load3(p.w, i);
        const Real ri = p.radius(i), mi = p.mass(i);
        for (int k = have_pairs ? offset(i) : 0; k < end; ++k) {
          const int j = second(k);
          const V3 d = box.delta(xi, load3(p.x, j));
          const Real dist = norm(d);
          const Real rj = p.radius(j);
          const Real u = ri + rj - dist;
          overlap(k) = u;
          if (!law.engaged(hist, k, u) || dist <= 0) {
            Law::release(hist, k);
            store3(force, k, V3{0, 0, 0});
            store3(moment, k, V3{0, 0, 0});
            continue;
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
          // M_i = (x_c - x_i) x (-f) = -l_i n x f;  M_j = (x_c - x_j) x f = -l_j n x f.
          const V3 t = cross(g.n, f);
          store3(force, k, f);
          store3(moment, k, -g.lj * t);
          fi = fi - f;
          mom_i = mom_i - g.li * t;
        }
        store3(p.f_own, i, fi);
        store3(p.m_own, i, mom_i);
      });
}

}  // namespace dem
