// Whole-sample measurements by deterministic chunked sums (kernels/reduce.hpp): energies,
// unbalanced force, contact counts and wall loads.
#pragma once

#include "kernels/clump_motion.hpp"
#include "kernels/integrate.hpp"
#include "kernels/reduce.hpp"

namespace dem {

struct BallSums {
  double kinetic = 0;     // J, translational, from the half-step velocities
  double rotational = 0;  // J
  double net_force = 0;   // N, sum of |F| (unbalanced force)
};

// Free balls only: a clump member's motion and unbalanced force are its clump's (clump_sums).
template <class Exec>
BallSums ball_sums(const Exec& exec, const ParticleViews& p) {
  auto s = chunked_sum<3>(
      exec, p.n, KOKKOS_LAMBDA(const int b, double* acc) {
        if (p.body(b) >= 0) return;
        acc[0] += 0.5 * p.mass(b) * norm2(load3(p.v, b));
        acc[1] += 0.5 * p.inertia(b) * norm2(load3(p.w, b));
        acc[2] += norm(load3(p.f, b));
      });
  return {s[0], s[1], s[2]};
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
                   const WallLaw& law, const WallContactState<WallLaw>& state, int wall) {
  auto f = state.force[wall];
  auto hist = state.history[wall];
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
        acc[5] += law.stored_energy(hist, b, c.overlap, p.radius(b));
        acc[6] += norm(fw);
      });
  WallSums out;
  for (int q = 0; q < 3; ++q) out.force[q] = s[q];
  out.radial = s[3], out.contacts = s[4], out.stored = s[5], out.magnitude_sum = s[6];
  return out;
}

}  // namespace dem
