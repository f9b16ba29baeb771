// Per-ball step (SPEC 3, steps 2-3): gather the pair forces in a fixed order, add the wall
// contacts and gravity, apply local damping and advance with centred differences
//   v(t+dt/2) = v(t-dt/2) + (F/m + g) dt,  w(t+dt/2) = w(t-dt/2) + (M/I) dt,
//   x(t+dt)   = x(t) + v(t+dt/2) dt.
// Fused so a step costs one pass over the balls: the affine remap of a deforming periodic
// box is applied here too (`box` is the box after this step's deformation). Returns the
// largest squared displacement since the last neighbour build (the rebuild trigger).
// Members of clumps only get their force and moment here; move_clumps moves them. Fixed
// balls (body kFixedBody) get them too and never move; `has_clumps` is set for either, so
// that the generic loop, which knows both, runs.
// The net force and moment of a free ball are stored only when `mp.store_forces` is set (the
// last step before the engine is read): nothing inside a step reads them, and at 1e6 balls
// the two stores are 5 % of the memory traffic.
#pragma once

#include "kernels/box.hpp"
#include "kernels/contact_set.hpp"
#include "kernels/integrate_avx512.hpp"
#include "kernels/schedule.hpp"
#include "kernels/walls.hpp"

namespace dem {

// Contact law of each wall (its own stiffness and friction).
template <class Law>
struct WallLaws {
  Law l[kMaxWalls];
};

// Per-ball state of the ball-wall contacts.
template <class Law>
struct WallContactState {
  typename Law::History history[kMaxWalls];  // per ball, one array per wall
  Vec3View force[kMaxWalls];                 // N, force of each ball on each wall
};

struct MotionParams {
  Real dt = 0;
  Real gravity[3] = {0, 0, 0};
  Real alpha = 0;             // local damping coefficient
  Real remap[3] = {1, 1, 1};  // affine box deformation of this step (periodic axes)
  bool store_forces = true;   // keep F and M of free balls in p.f, p.m
};

// Local non-viscous damping: each component reduced by alpha |F_c| sign(v_c).
KOKKOS_INLINE_FUNCTION Real damp(Real f, Real v, Real alpha) {
  return f - alpha * dabs(f) * dsign(v);
}

template <class Exec, class WallLaw>
double integrate(const Exec& exec, const ParticleViews& p, const PairData& set,
                 const WallSet& walls, const WallLaws<WallLaw>& laws,
                 const WallContactState<WallLaw>& wall_state, const Box& box,
                 const MotionParams& mp, [[maybe_unused]] bool has_clumps) {
  const int nwalls = walls.count;
  // The ball-wall contacts of ball b, subtracted from its pair sums f and m in wall order.
  auto add_wall_contacts = KOKKOS_LAMBDA(const int b, const V3 xb, const V3 vb, const V3 wb,
                                         const Real rb, const Real mb, V3& f, V3& m) {
    for (int w = 0; w < nwalls; ++w) {
      const WallContact c = wall_may_touch(walls.wall[w], xb, rb)
                                ? wall_contact(walls.wall[w], xb, rb)
                                : WallContact{false, {0, 0, 0}, 0, {0, 0, 0}};
      if (!c.touching) {
        WallLaw::reset(wall_state.history[w], b);
        store3(wall_state.force[w], b, V3{0, 0, 0});
        continue;
      }
      ContactGeometry g;
      g.n = c.n;
      g.overlap = c.overlap;
      g.li = rb - Real(0.5) * c.overlap;
      g.lj = 0;
      g.vrel = contact_point_velocity(vb, wb, g.li, c.wall_velocity, V3{0, 0, 0}, 0, c.n);
      g.spin = Real(0.5) * wb;
      g.m_eff = mb;
      const V3 fw = laws.l[w].force(wall_state.history[w], b, g, mp.dt);
      store3(wall_state.force[w], b, fw);
      f = f - fw;
      m = m - g.li * cross(c.n, fw);
    }
  };
  auto step = KOKKOS_LAMBDA(const int b, double& disp2) {
    const Real rb = p.radius(b);
    const BallPairSum sums = sum_pair_results(set, b, rb);
    V3 f = sums.f, m = sums.m;
    const V3 xb = load3(p.x, b);
    V3 vb = load3(p.v, b), wb = load3(p.w, b);
    const Real mb = p.mass(b);
    add_wall_contacts(b, xb, vb, wb, rb, mb, f, m);
    if (p.body(b) >= 0) {  // clump member: gravity acts on the clump's mass
      store3(p.f, b, f);
      store3(p.m, b, m);
      return;
    }
    if (p.body(b) == kFixedBody) {  // a fixed ball: its forces are kept, it never moves
      if (mp.store_forces) {
        store3(p.f, b, f);
        store3(p.m, b, m);
      }
      return;
    }
    f = f + mb * V3{mp.gravity[0], mp.gravity[1], mp.gravity[2]};
    if (mp.store_forces) {
      store3(p.f, b, f);
      store3(p.m, b, m);
    }
    const Real dtm = mp.dt / mb, dti = mp.dt / p.inertia(b);
    vb = vb +
         dtm * V3{damp(f.x, vb.x, mp.alpha), damp(f.y, vb.y, mp.alpha), damp(f.z, vb.z, mp.alpha)};
    wb = wb +
         dti * V3{damp(m.x, wb.x, mp.alpha), damp(m.y, wb.y, mp.alpha), damp(m.z, wb.z, mp.alpha)};
    store3(p.v, b, vb);
    store3(p.w, b, wb);
    V3 xn = xb + mp.dt * vb;
    xn = V3{box.lo[0] + (xn.x - box.lo[0]) * mp.remap[0],
            box.lo[1] + (xn.y - box.lo[1]) * mp.remap[1],
            box.lo[2] + (xn.z - box.lo[2]) * mp.remap[2]};
    store3(p.x, b, V3{box.wrap(0, xn.x), box.wrap(1, xn.y), box.wrap(2, xn.z)});
    const double d2 = norm2(box.delta(load3(p.x_ref, b), xn));
    if (d2 > disp2) disp2 = d2;
  };
#ifdef DEM_HAVE_AVX512
  if (!has_clumps) return integrate_avx512(exec, p, set, box, mp, step, nwalls, add_wall_contacts);
#endif
  return max_over_items(exec, "integrate", p.n, steal_work(p.n), 128, step);
}

}  // namespace dem
