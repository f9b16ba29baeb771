// Whole-sample measurements by deterministic chunked sums (kernels/reduce.hpp): energies,
// unbalanced force, contact counts and wall loads.
#pragma once

#include "kernels/clump_motion.hpp"
#include "kernels/integrate.hpp"
#include "kernels/reduce.hpp"

namespace dem {

struct BallSums {
  double kinetic = 0;     // J, translational, from the full-step velocities v(t)
  double rotational = 0;  // J
  double net_force = 0;   // N, sum of |F| (unbalanced force)
  double potential = 0;   // J, -sum m g . x(t) (gravity)
  double excess = 0;      // J, sum dt^2 |F|^2 / 8m + dt^2 |M|^2 / 8I (see full_step_velocity)
};

// The last step's motion: v(t) from v(t + dt/2) and the force F(t) that made it.
struct LastStep {
  Real dt = 0;  // s (0: v(t) is taken as v(t + dt/2))
  Real alpha = 0;
  Real gravity[3] = {0, 0, 0};
};

// One component of the full-step velocity (issue 33.3): the stored velocity is v(t + dt/2) =
// v(t - dt/2) + (dt/m) damp(F, v(t - dt/2)) (kernels/integrate.hpp), so
// v(t) = (v(t - dt/2) + v(t + dt/2))/2, the sign that damp() took solved for: positive if that
// makes v(t - dt/2) positive, else negative if that makes it negative, else none. Energies from
// v(t) and the overlaps U(t) are synchronised; the half-step kinetic energy with U(t) overshoots
// the energy of an elastic impact by O(w dt); v(t) by exactly the `excess`
// sum dt^2 |F(t)|^2 / 8m (+ rotation), which the leapfrog's conserved energy
// 1/2 m v(t - dt/2) . v(t + dt/2) + V(x(t)) of linear (and constant) forces lacks.
KOKKOS_INLINE_FUNCTION Real full_step_velocity(Real v_next, Real f, Real dt_over_m, Real alpha) {
  const Real a = dabs(f) * alpha;
  const Real up = v_next - dt_over_m * (f - a), down = v_next - dt_over_m * (f + a);
  const Real before = up > 0 ? up : (down < 0 ? down : v_next - dt_over_m * f);
  return Real(0.5) * (before + v_next);
}

// Free balls only: a clump member's motion and unbalanced force are its clump's (clump_sums).
// p.f and p.m hold F(t) and M(t) of the last step (MotionParams::store_forces).
template <class Exec>
BallSums ball_sums(const Exec& exec, const ParticleViews& p, const LastStep& last) {
  auto s = chunked_sum<5>(
      exec, p.n, KOKKOS_LAMBDA(const int b, double* acc) {
        if (p.body(b) >= 0) return;
        const Real m = p.mass(b), inertia = p.inertia(b);
        const V3 v = load3(p.v, b), w = load3(p.w, b), f = load3(p.f, b), mo = load3(p.m, b);
        const Real tm = last.dt / m, ti = last.dt / inertia;
        const V3 vt{full_step_velocity(v.x, f.x, tm, last.alpha),
                    full_step_velocity(v.y, f.y, tm, last.alpha),
                    full_step_velocity(v.z, f.z, tm, last.alpha)};
        const V3 wt{full_step_velocity(w.x, mo.x, ti, last.alpha),
                    full_step_velocity(w.y, mo.y, ti, last.alpha),
                    full_step_velocity(w.z, mo.z, ti, last.alpha)};
        acc[0] += 0.5 * m * norm2(vt);
        acc[1] += 0.5 * inertia * norm2(wt);
        acc[2] += norm(f);
        // x(t) = x(t + dt) - dt v(t + dt/2).
        const V3 x = load3(p.x, b) - last.dt * v;
        acc[3] -= m * (last.gravity[0] * x.x + last.gravity[1] * x.y + last.gravity[2] * x.z);
        acc[4] += 0.125 * last.dt * last.dt * (norm2(f) / m + norm2(mo) / inertia);
      });
  return {s[0], s[1], s[2], s[3], s[4]};
}

// Kinetic energy (1/2 M V^2, 1/2 omega . L) and unbalanced force of the clumps.
template <class Exec>
BallSums clump_sums(const Exec& exec, const ClumpViews& c) {
  if (c.n == 0) return {};
  auto s = chunked_sum<3>(
      exec, c.n, KOKKOS_LAMBDA(const int k, double* acc) {
        acc[0] += 0.5 * c.mass(k) * norm2(load3(c.v, k));
        acc[1] += 0.5 * dot(load3(c.w, k), load3(c.L, k));
        acc[2] += norm(load3(c.f, k));
      });
  return {s[0], s[1], s[2]};
}

// The largest unbalanced force |F| of a free ball or a clump (N); order independent, so the
// maximum is deterministic.
template <class Exec>
double max_net_force(const Exec& exec, const ParticleViews& p, const ClumpViews& c) {
  const double balls = parallel_max(
      exec, p.n,
      KOKKOS_LAMBDA(int b) { return p.body(b) >= 0 ? 0.0 : double(norm(load3(p.f, b))); });
  const double clumps =
      c.n > 0 ? parallel_max(
                    exec, c.n, KOKKOS_LAMBDA(int k) { return double(norm(load3(c.f, k))); })
              : 0.0;
  return balls > clumps ? balls : clumps;
}

struct PairSums {
  double touching = 0;   // engaged ball-ball contacts
  double force_sum = 0;  // N, sum of |F| over them
  double stored = 0;     // J, elastic energy held by the contacts
  double bonded = 0;     // intact bonds
  double removed = 0;    // pairs in the list whose bond was removed
};

template <class Exec, class Law>
PairSums pair_sums(const Exec& exec, const Law& law, const ContactSet<Law>& set) {
  auto overlap = set.results.overlap;
  auto force = set.results.force;
  auto hist = set.history;
  auto s = chunked_sum<5>(
      exec, set.pairs.count, KOKKOS_LAMBDA(const int k, double* acc) {
        const Real u = overlap(k);
        const int bond = law.bond_state(hist, k);
        acc[3] += bond == kBonded ? 1.0 : 0.0;
        acc[4] += bond == kRemoved ? 1.0 : 0.0;
        if (!law.engaged(hist, k, u)) return;
        acc[0] += 1.0;
        acc[1] += norm(load3(force, k));
        acc[2] += law.stored_energy(hist, k, u);
      });
  return {s[0], s[1], s[2], s[3], s[4]};
}

// The stability guard's overlap check: the largest overlap over the radius of the smaller
// ball, and the lowest index that has it (so the site is the same for any thread count).
struct OverlapPeak {
  double ratio = 0;
  int index = -1;  // pair (ball-ball) or ball (ball-wall); -1: nothing touches
};

template <class Exec, class Ratio>
OverlapPeak overlap_peak(const Exec& exec, int n, const Ratio& ratio) {
  OverlapPeak peak;
  peak.ratio = parallel_max(exec, n, ratio);
  if (!(peak.ratio > 0)) return peak;
  const double target = peak.ratio;
  int first = n;
  Kokkos::parallel_reduce(
      "overlap_peak_site", Kokkos::RangePolicy<Exec>(exec, 0, n),
      KOKKOS_LAMBDA(const int k, int& m) {
        if (ratio(k) == target && k < m) m = k;
      },
      Kokkos::Min<int>(first));
  peak.index = first;
  return peak;
}

template <class Exec, class Law>
OverlapPeak pair_overlap_peak(const Exec& exec, const ParticleViews& p,
                              const ContactSet<Law>& set) {
  auto overlap = set.results.overlap;
  auto first = set.pairs.first;
  auto second = set.pairs.second;
  return overlap_peak(
      exec, set.pairs.count, KOKKOS_LAMBDA(const int k)->double {
        const Real u = overlap(k);
        if (!(u > 0)) return 0.0;
        const Real ri = p.radius(first(k)), rj = p.radius(second(k));
        return u / (ri < rj ? ri : rj);
      });
}

template <class Exec>
OverlapPeak wall_overlap_peak(const Exec& exec, const ParticleViews& p, const WallParams& w) {
  return overlap_peak(
      exec, p.n, KOKKOS_LAMBDA(const int b)->double {
        const WallContact c = wall_contact(w, load3(p.x, b), p.radius(b));
        return c.touching && c.overlap > 0 ? c.overlap / p.radius(b) : 0.0;
      });
}

struct WallSums {
  double force[3] = {0, 0, 0};  // N, total force of the balls on the wall
  double radial = 0;            // N, compressive normal load (platen: along -n; cylinder: radial)
  double contacts = 0;
  double stored = 0;         // J
  double magnitude_sum = 0;  // N, sum of |F| over the wall's contacts
};

template <class Exec, class WallLaw>
WallSums wall_sums(const Exec& exec, const ParticleViews& p, const WallParams& w,
                   const WallLaw& law, const WallContactState<WallLaw>& state, int wall,
                   Real dt = 0) {
  auto f = state.force[wall];
  auto hist = state.history[wall];
  // The stored energy at the time of the forces (t, one step back): the ball at
  // x(t + dt) - dt v(t + dt/2), the wall where it was before its last move.
  WallParams before = w;
  for (int a = 0; a < 3; ++a) before.p[a] -= dt * w.vel[a];
  before.radius -= dt * w.radial_vel;
  auto s = chunked_sum<7>(
      exec, p.n, KOKKOS_LAMBDA(const int b, double* acc) {
        const V3 fw = load3(f, b);
        if (fw.x == 0 && fw.y == 0 && fw.z == 0) return;
        const WallContact c = wall_contact(w, load3(p.x, b), p.radius(b));
        acc[0] += fw.x, acc[1] += fw.y, acc[2] += fw.z;
        // Platen: the load along its outward normal (a ball at the back face or the rim
        // counts with its axial part); cylinder: the outward radial load.
        acc[3] +=
            w.type == kPlaten ? -(fw.x * w.n[0] + fw.y * w.n[1] + fw.z * w.n[2]) : dot(fw, c.n);
        acc[4] += 1.0;
        const WallContact then =
            wall_contact(before, load3(p.x, b) - dt * load3(p.v, b), p.radius(b));
        acc[5] += law.stored_energy(hist, b, then.touching ? then.overlap : Real(0), p.radius(b));
        acc[6] += norm(fw);
      });
  WallSums out;
  for (int q = 0; q < 3; ++q) out.force[q] = s[q];
  out.radial = s[3], out.contacts = s[4], out.stored = s[5], out.magnitude_sum = s[6];
  return out;
}

}  // namespace dem
