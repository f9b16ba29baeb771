// Critical timestep of a mass-spring system (SPEC 4, Eq. 3.10-3.11): per ball
// t_crit = min( sqrt(m / k_tran), sqrt(I / k_rot) ) with k_tran the sum of normal + shear
// stiffnesses of its contacts and k_rot the sum of Ks l^2; the minimum over balls.
// A ball without contacts is counted as touching one ball like itself. A wall counts for a
// ball that touches it or can touch it before the next estimate: the ball's gap to the wall
// is below the reach skin + (|v| + wall speed) T + |g| T^2 / 2 over the horizon T until the
// next estimate (a ball in flight onto a stiff platen must not find dt too large for it when
// it lands, issue 33.1); of the walls within reach only the stiffest counts (one is met at a
// time), and only a touching wall is one of its contacts. The conservative
// variant (used while a pack is being grown) assumes the kissing number of contacts, since
// contacts appear faster than a periodic re-estimate would see them.
#pragma once

#include "kernels/box.hpp"
#include "kernels/contact_set.hpp"
#include "kernels/integrate.hpp"
#include "kernels/reduce.hpp"

namespace dem {

struct CriticalStep {
  double t_crit = 0;  // s
  int ball = -1;      // a limiting ball (ties broken arbitrarily)
};

inline constexpr int kKissingNumber = 12;

// How far ahead the estimate looks for ball-wall contacts (see the header comment).
struct WallReach {
  Real skin = 0;     // m, always counted (the neighbour skin)
  Real horizon = 0;  // s, time until the next estimate
  Real accel = 0;    // m/s^2, |gravity|
};

template <class Exec, class Law, class WallLaw>
CriticalStep critical_timestep(const Exec& exec, const ParticleViews& p, const ContactSet<Law>& set,
                               const Law& law, const Box& box, const WallSet& walls,
                               const WallLaws<WallLaw>& laws, bool conservative,
                               const WallReach& reach = {}) {
  auto offset = set.pairs.offset;
  auto rev_offset = set.reverse.offset;
  auto rev_pairs = set.reverse.pairs;
  auto first = set.pairs.first;
  auto second = set.pairs.second;
  auto hist = set.history;
  // Bounds for contacts that do not exist yet (no contacts, conservative mode): the
  // stiffness of a fresh contact.
  const Real kn = law.normal_stiffness(), ks = law.shear_stiffness();
  Real wall_k = 0, wall_ks = 0;
  for (int w = 0; w < walls.count; ++w) {
    if (!walls.wall[w].active) continue;
    wall_k += laws.l[w].normal_stiffness() + laws.l[w].shear_stiffness();
    wall_ks += laws.l[w].shear_stiffness();
  }
  const bool have_pairs = set.pairs.count > 0;
  const MinAt best = parallel_min_at(
      exec, p.n, KOKKOS_LAMBDA(const int b) {
        const Real rb = p.radius(b);
        const V3 xb = load3(p.x, b);
        double kt = 0, kr = 0;
        int contacts = 0;
        if (have_pairs) {
          // Overlaps are recomputed here so the estimate never changes contact state; the
          // stiffness is each contact's instantaneous one.
          auto add = [&](int other, int k) {
            const Real u = rb + p.radius(other) - norm(box.delta(xb, load3(p.x, other)));
            if (!law.engaged(hist, k, u)) return;
            const Real l = rb - Real(0.5) * (u > 0 ? u : Real(0));
            const Real kn_k = law.normal_stiffness(hist, k), ks_k = law.shear_stiffness(hist, k);
            kt += kn_k + ks_k, kr += ks_k * l * l, ++contacts;
          };
          for (int k = offset(b); k < offset(b + 1); ++k) add(second(k), k);
          for (int q = rev_offset(b); q < rev_offset(b + 1); ++q) {
            const int k = rev_pairs(q);
            add(first(k), k);
          }
        }
        const Real th = reach.horizon;
        const Real ahead =
            reach.skin + norm(load3(p.v, b)) * th + Real(0.5) * reach.accel * th * th;
        Real reach_k = 0, reach_ks = 0;  // the stiffest wall within reach, not touching
        for (int w = 0; w < walls.count; ++w) {
          const WallParams& wp = walls.wall[w];
          const Real wall_speed = norm(V3{wp.vel[0], wp.vel[1], wp.vel[2]}) + dabs(wp.radial_vel);
          // Touching, or within reach: the ball, grown by the reach, touches the wall. Only a
          // touching wall is a contact (the ball's fresh ball-ball contact is added below).
          const Real wks = laws.l[w].shear_stiffness(), wk = laws.l[w].normal_stiffness() + wks;
          if (wall_contact(wp, xb, rb).touching) {
            kt += wk, kr += wks * rb * rb, ++contacts;
          } else if (wk > reach_k && wall_contact(wp, xb, rb + ahead + wall_speed * th).touching) {
            reach_k = wk, reach_ks = wks;
          }
        }
        kt += reach_k, kr += reach_ks * rb * rb;
        if (conservative) {
          kt = kKissingNumber * (kn + ks) + wall_k;
          kr = (kKissingNumber * ks + wall_ks) * rb * rb;
        } else if (contacts == 0) {
          kt += kn + ks;
          kr += ks * rb * rb;
        }
        double t = kt > 0 ? dsqrt(p.mass(b) / kt) : 1e300;
        if (kr > 0) {
          const double tr = dsqrt(p.inertia(b) / kr);
          if (tr < t) t = tr;
        }
        return t;
      });
  return {best.value, best.index};
}

}  // namespace dem
