// Persistent ball-ball contact set: the Verlet pair list plus per-pair results and the
// contact law's history. History survives a rebuild by matching each new pair by the global
// ids of its balls against the previous list (their local indices in the order that list was
// built for, then a binary search in the first ball's sorted segment), never by recomputing
// it (ARCHITECTURE.md, Storage): it survives a reordering of the balls between the two lists.
// Arrays are allocated for the list they hold.
#pragma once

#include <cstddef>
#include <type_traits>

#include "kernels/contact/bond.hpp"
#include "kernels/neighbour_list.hpp"

namespace dem {

// The moments follow from n x F: M_i = (x_c - x_i) x (-F) = -l_i n x F and
// M_j = (x_c - x_j) x F = -l_j n x F, with l = R - U/2 for either ball, so each ball's
// gather forms its own moment from its radius and the overlap (SPEC 3, step 2), and no
// per-pair moment is stored.
struct PairResults {
  Vec3View force;    // N, force on the second ball of each pair
  Vec3View torque;   // N, n x force (n from the first ball to the second)
  RealView overlap;  // m, <= 0 when apart
};

// The law-independent part of a contact set: what the per-ball gather reads.
struct PairData {
  PairList pairs;
  ReverseIndex reverse;
  PairResults results;
};

// Net pair force and moment on ball b: the pairs in which b is first (ascending second
// ball), then those in which it is second (ascending pair index), so the same order for any
// thread count. Shared by the generic and the SIMD per-ball kernels (bit-identical sums).
// rb: ball b's radius; the moment of pair k on b is -(rb - U/2) n x F in either role.
struct BallPairSum {
  V3 f{0, 0, 0}, m{0, 0, 0};
};
KOKKOS_FORCEINLINE_FUNCTION V3 pair_moment_arm_term(const PairResults& r, int k, Real rb) {
  return (rb - Real(0.5) * r.overlap(k)) * load3(r.torque, k);
}
KOKKOS_FORCEINLINE_FUNCTION BallPairSum sum_pair_results(const PairData& set, int b, Real rb) {
  BallPairSum s;
  if (set.pairs.count > 0)
    for (int k = set.pairs.offset(b); k < set.pairs.offset(b + 1); ++k) {
      s.f = s.f - load3(set.results.force, k);
      s.m = s.m - pair_moment_arm_term(set.results, k, rb);
    }
  for (int q = set.reverse.offset(b); q < set.reverse.offset(b + 1); ++q) {
    const int k = set.reverse.pairs(q);
    s.f = s.f + load3(set.results.force, k);
    s.m = s.m - pair_moment_arm_term(set.results, k, rb);
  }
  return s;
}

// Whether `law` draws its bond strengths per bond (BondStrength::per_bond); false for laws
// without bonds.
template <class Law>
bool draws_bond_strengths(const Law& law) {
  if constexpr (Law::kBonds)
    return law.bonds.strength.per_bond();
  else
    return false;
}

// The law's history for `cap` pairs; laws with bonds hold the bond strengths per pair only
// where `per_bond_strengths` (BallContacts: the law draws them per bond, draws_bond_strengths,
// or bonds carried from elsewhere keep their own).
template <class Law>
typename Law::History allocate_history(int cap, bool per_bond_strengths) {
  if constexpr (Law::kBonds)
    return Law::allocate(cap, per_bond_strengths);
  else
    return Law::allocate(cap);
}

template <class Law>
struct ContactSet {
  PairList pairs;
  ReverseIndex reverse;
  PairResults results;
  typename Law::History history;
  int capacity = 0;
  // The balls' global ids and id -> local map of the order the pair indices refer to (the
  // particles' views at the build: a reordering allocates new ones).
  GidView gid;
  IntView local_of;

  // Sized exactly: every rebuild allocates a fresh set (BallContacts::adopt).
  void reserve(int count, bool per_bond_strengths = true) {
    if (count <= capacity) return;
    const int cap = count;
    results.force = Vec3View("pair_force", cap);
    results.torque = Vec3View("pair_torque", cap);
    results.overlap = RealView("pair_overlap", cap);
    history = allocate_history<Law>(cap, per_bond_strengths);
    capacity = cap;
  }

  // Bytes of every array the set holds: the pair list and its reverse index, the per-pair
  // results and the law's history (a memory statement, docs/performance.md).
  std::size_t bytes() const {
    std::size_t sum = 0;
    auto add = [&sum](const auto& view) {
      sum += view.span() * sizeof(typename std::decay_t<decltype(view)>::value_type);
    };
    add(pairs.offset), add(pairs.first), add(pairs.second);
    add(reverse.offset), add(reverse.pairs);
    add(results.force), add(results.torque), add(results.overlap);
    history.each([&](const char*, const auto& view) { add(view); });
    return sum;
  }
};

// The bond state `memory` holds for fresh pair k = (i, j); nothing for laws without bonds.
// (A function, not an `if constexpr` in the kernel: device lambdas cannot first-capture
// variables inside one.)
template <class Law>
KOKKOS_INLINE_FUNCTION void restore_bond_state([[maybe_unused]] const typename Law::History& h,
                                               [[maybe_unused]] int k,
                                               [[maybe_unused]] const BondMemory& memory,
                                               [[maybe_unused]] const GidView& gid,
                                               [[maybe_unused]] int i, [[maybe_unused]] int j) {
  if constexpr (Law::kBonds)
    if (memory.count > 0) h.b.state(k) = remembered_state(memory, pair_key(gid(i), gid(j)));
}

// The pair of `set` that holds balls {ga, gb} (global ids), -1 when it has none: local
// indices in the set's own order, then a binary search in the first one's segment.
template <class Law>
KOKKOS_INLINE_FUNCTION int find_pair(const ContactSet<Law>& set, GlobalId ga, GlobalId gb) {
  const GlobalId held = static_cast<GlobalId>(set.local_of.extent(0));
  if (set.pairs.count == 0 || ga >= held || gb >= held) return -1;
  const int a = set.local_of(ga), b = set.local_of(gb);
  if (a < 0 || b < 0) return -1;
  const int i = ga < gb ? a : b, j = ga < gb ? b : a;  // held by the smaller id
  int lo = set.pairs.offset(i), hi = set.pairs.offset(i + 1) - 1;
  while (lo <= hi) {
    const int mid = (lo + hi) / 2;
    const int s = set.pairs.second(mid);
    if (s == j) return mid;
    if (s < j)
      lo = mid + 1;
    else
      hi = mid - 1;
  }
  return -1;
}

// Copies history from `old_set` into `fresh` for the pairs present in both (matched by the
// balls' global ids, `p` the particles `fresh` was built for), and the last step's pair forces
// where `old_set` still holds them; new pairs start from the law's reset state (with the bond
// state `memory` holds for them, laws with bonds) and no force.
template <class Exec, class Law>
void carry_history(const Exec& exec, const ContactSet<Law>& old_set, ContactSet<Law>& fresh,
                   const ParticleViews& p, const BondMemory& memory = {}) {
  const int count = fresh.pairs.count;
  auto first = fresh.pairs.first;
  auto second = fresh.pairs.second;
  auto new_hist = fresh.history;
  auto new_overlap = fresh.results.overlap;
  auto old_hist = old_set.history;
  auto old_overlap = old_set.results.overlap;
  const PairResults old_results = old_set.results, new_results = fresh.results;
  const bool results = old_set.results.force.extent(0) > 0;
  auto gid = p.gid;
  const ContactSet<Law> old = old_set;
  Kokkos::parallel_for(
      "carry_history", Kokkos::RangePolicy<Exec>(exec, 0, count), KOKKOS_LAMBDA(const int k) {
        const int i = first(k);
        const int j = second(k);
        const int found = find_pair(old, gid(i), gid(j));
        if (found >= 0) {
          Law::copy(old_hist, found, new_hist, k);
          new_overlap(k) = old_overlap(found);
        } else {
          Law::reset(new_hist, k);
          new_overlap(k) = 0;
          restore_bond_state<Law>(new_hist, k, memory, gid, i, j);
        }
        if (results) {
          const V3 zero{0, 0, 0};
          store3(new_results.force, k, found >= 0 ? load3(old_results.force, found) : zero);
          store3(new_results.torque, k, found >= 0 ? load3(old_results.torque, found) : zero);
        }
      });
  exec.fence();
}

}  // namespace dem
