// Contact bonds (SPEC 5.3): per-contact bond state, strengths phi_n and phi_s (N) fixed or
// drawn per bond from a normal distribution, and the record of every break. Draws are a
// hash of (seed, the two global ids), so a bond's strength does not depend on when, in
// which order or on how many threads it was created.
#pragma once

#include <cstdint>

#include "kernels/math.hpp"
#include "kernels/types.hpp"

namespace dem {

// Bond state of a contact. Broken and removed pairs are remembered (also after they leave
// the neighbour list, see Engine) and never bond again.
enum BondState : int {
  kUnbonded = 0,  // never bonded: Coulomb friction mu of the contact law
  kBonded = 1,    // carries tension, cannot slip (may roll)
  kBroken = 2,    // failed in tension or shear: friction mu
  kRemoved = 3,   // removed before loading: friction mu_removed
};

enum BreakMode : int { kTensileBreak = 1, kShearBreak = 2 };

struct BreakEvent {
  double time = 0;            // s, simulated time of the step
  GlobalId gi = -1, gj = -1;  // the pair's global ids, gi < gj
  Real x = 0, y = 0, z = 0;   // m, contact point
  int mode = 0;               // BreakMode
};

// Device log of breaks: a counter and a buffer with room for every bond that can break
// before the engine drains the log at the next neighbour rebuild (a bond breaks once;
// BallContacts::size_log).
struct BreakLog {
  Kokkos::View<BreakEvent*, MemSpace> events;
  Kokkos::View<int, MemSpace> count;
};

struct BondStrength {
  Real normal_mean = 0;  // N, phi_n (4 sigma_c R^2 from a grain strength)
  Real normal_sd = 0;    // N, 0: every bond has the mean
  Real shear_mean = 0;   // N, phi_s (4 tau_c R^2)
  Real shear_sd = 0;     // N
  std::uint64_t seed = 1;

  // Strengths drawn per bond (either sd > 0) are held per pair; fixed ones are not stored:
  // every bond has the means (BondHistory::normal_strength).
  KOKKOS_INLINE_FUNCTION bool per_bond() const { return normal_sd > 0 || shear_sd > 0; }
};

struct BondParams {
  BondStrength strength;
  int bond_new_contacts = 0;  // 1: a never-bonded pair bonds when it touches
  Real removed_friction = 0;  // Coulomb coefficient of removed-bond contacts
  double time = 0;            // s, time of the current step (break records)
  BreakLog log;
};

// phi_n and phi_s are empty when the strengths are fixed (BondStrength::per_bond): 16 bytes
// per pair less to hold and to read at every step (docs/performance.md, Memory per ball).
struct BondHistory {
  IntView state;   // BondState
  RealView phi_n;  // N
  RealView phi_s;  // N

  KOKKOS_INLINE_FUNCTION bool stores_strengths() const { return phi_n.extent(0) > 0; }
  KOKKOS_INLINE_FUNCTION Real normal_strength(int k, const BondStrength& s) const {
    return stores_strengths() ? phi_n(k) : s.normal_mean;
  }
  KOKKOS_INLINE_FUNCTION Real shear_strength(int k, const BondStrength& s) const {
    return stores_strengths() ? phi_s(k) : s.shear_mean;
  }
  template <class F>
  void each(F&& f) const {
    f("bond_state", state);
    if (stores_strengths()) {
      f("bond_phi_n", phi_n);
      f("bond_phi_s", phi_s);
    }
  }
};

// The state and strength arrays for `cap` pairs.
inline BondHistory allocate_bonds(int cap, bool per_bond_strengths) {
  if (!per_bond_strengths) return {IntView("bond_state", cap), {}, {}};
  return {IntView("bond_state", cap), RealView("bond_phi_n", cap), RealView("bond_phi_s", cap)};
}

// Key of the unordered pair {gi, gj} of global ids: the smaller id, then the larger (both
// 64-bit, so every pair of ids has its own key), ordered lexicographically.
struct PairKey {
  std::uint64_t lo = 0, hi = 0;
  KOKKOS_INLINE_FUNCTION bool operator==(const PairKey& o) const {
    return lo == o.lo && hi == o.hi;
  }
  KOKKOS_INLINE_FUNCTION bool operator<(const PairKey& o) const {
    return lo < o.lo || (lo == o.lo && hi < o.hi);
  }
};
KOKKOS_INLINE_FUNCTION PairKey pair_key(GlobalId gi, GlobalId gj) {
  return {static_cast<std::uint64_t>(gi < gj ? gi : gj),
          static_cast<std::uint64_t>(gi < gj ? gj : gi)};
}

// Pairs whose bond broke or was removed, sorted by key: they never bond again, also after
// leaving the neighbour list and touching again.
struct BondMemory {
  Kokkos::View<PairKey*, MemSpace> keys;
  IntView state;  // kBroken or kRemoved
  int count = 0;
};

KOKKOS_INLINE_FUNCTION int remembered_state(const BondMemory& m, const PairKey& key) {
  int lo = 0, hi = m.count - 1;
  while (lo <= hi) {
    const int mid = (lo + hi) / 2;
    const PairKey k = m.keys(mid);
    if (k == key) return m.state(mid);
    if (k < key)
      lo = mid + 1;
    else
      hi = mid - 1;
  }
  return kUnbonded;
}

KOKKOS_INLINE_FUNCTION std::uint64_t mix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Uniform in (0, 1) for the unordered pair {gi, gj}, stream `s` of `seed`.
KOKKOS_INLINE_FUNCTION double pair_uniform(std::uint64_t seed, GlobalId gi, GlobalId gj, int s) {
  const std::uint64_t lo = static_cast<std::uint64_t>(gi < gj ? gi : gj);
  const std::uint64_t hi = static_cast<std::uint64_t>(gi < gj ? gj : gi);
  const std::uint64_t h = mix64(mix64(mix64(seed) ^ lo) ^ (hi << 1 | 1) ^ mix64(s + 7));
  return (static_cast<double>(h >> 11) + 0.5) * 0x1.0p-53;
}

// Standard normal draw for the pair (Box-Muller on two pair_uniform streams).
KOKKOS_INLINE_FUNCTION double pair_normal(std::uint64_t seed, GlobalId gi, GlobalId gj, int s) {
  const double u1 = pair_uniform(seed, gi, gj, 2 * s);
  const double u2 = pair_uniform(seed, gi, gj, 2 * s + 1);
  return dsqrt(-2.0 * dlog(u1)) * dcos(6.283185307179586 * u2);
}

// The strengths {phi_n, phi_s} of the bond between gi and gj (no truncation: a draw <= 0
// gives a bond that breaks at its first load).
struct BondStrengthPair {
  Real normal = 0, shear = 0;  // N
};
KOKKOS_INLINE_FUNCTION BondStrengthPair draw_bond_strengths(const BondStrength& s, GlobalId gi,
                                                            GlobalId gj) {
  // The sums are double (pair_normal); a float engine rounds them once, here.
  return {
      static_cast<Real>(s.normal_sd > 0
                            ? s.normal_mean + s.normal_sd * pair_normal(s.seed, gi, gj, 0)
                            : s.normal_mean),
      static_cast<Real>(s.shear_sd > 0 ? s.shear_mean + s.shear_sd * pair_normal(s.seed, gi, gj, 1)
                                       : s.shear_mean)};
}

// Bonds the contact, holding its strengths where the history stores them.
KOKKOS_INLINE_FUNCTION void make_bond(const BondStrength& s, const BondHistory& h, int k,
                                      GlobalId gi, GlobalId gj) {
  h.state(k) = kBonded;
  if (!h.stores_strengths()) return;
  const BondStrengthPair drawn = draw_bond_strengths(s, gi, gj);
  h.phi_n(k) = drawn.normal;
  h.phi_s(k) = drawn.shear;
}

KOKKOS_INLINE_FUNCTION void record_break(const BondParams& b, GlobalId gi, GlobalId gj, Real x,
                                         Real y, Real z, int mode) {
  const int slot = Kokkos::atomic_fetch_add(&b.log.count(), 1);
  if (slot < static_cast<int>(b.log.events.extent(0))) {
    BreakEvent e;
    e.time = b.time;
    e.gi = gi < gj ? gi : gj;
    e.gj = gi < gj ? gj : gi;
    e.x = x, e.y = y, e.z = z;
    e.mode = mode;
    b.log.events(slot) = e;
  }
}

}  // namespace dem
