// Persistent ball-ball contact set: the Verlet pair list plus per-pair results and the
// contact law's history. History survives a rebuild by matching each new pair (i, j)
// against the previous list (sorted, so a binary search in i's old segment), never by
// recomputing it (ARCHITECTURE.md, Storage). Arrays are allocated for the list they hold.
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
KOKKOS_INLINE_FUNCTION void restore_bond_state(
    [[maybe_unused]] const typename Law::History& h, [[maybe_unused]] int k,
    [[maybe_unused]] const BondMemory& memory,
    [[maybe_unused]] const Kokkos::View<int*, MemSpace>& gid, [[maybe_unused]] int i,
    [[maybe_unused]] int j) {
  if constexpr (Law::kBonds)
    if (memory.count > 0) h.b.state(k) = remembered_state(memory, pair_key(gid(i), gid(j)));
}

// Copies history from `old_set` into `fresh` for the pairs present in both; new pairs start
// from the law's reset state (with the bond state `memory` holds for them, laws with bonds).
template <class Exec, class Law>
void carry_history(const Exec& exec, const ContactSet<Law>& old_set, ContactSet<Law>& fresh,
                   const Kokkos::View<int*, MemSpace>& gid = {}, const BondMemory& memory = {}) {
  const int count = fresh.pairs.count;
  auto first = fresh.pairs.first;
  auto second = fresh.pairs.second;
  auto new_hist = fresh.history;
  auto new_overlap = fresh.results.overlap;
  auto old_hist = old_set.history;
  auto old_overlap = old_set.results.overlap;
  auto old_offset = old_set.pairs.offset;
  auto old_second = old_set.pairs.second;
  const bool have_old = old_set.pairs.count > 0;
  const int old_n = have_old ? static_cast<int>(old_offset.extent(0)) - 1 : 0;
  Kokkos::parallel_for(
      "carry_history", Kokkos::RangePolicy<Exec>(exec, 0, count), KOKKOS_LAMBDA(const int k) {
        const int i = first(k);
        const int j = second(k);
        int found = -1;
        if (have_old && i < old_n) {
          int lo = old_offset(i), hi = old_offset(i + 1) - 1;
          while (lo <= hi) {
            const int mid = (lo + hi) / 2;
            const int s = old_second(mid);
            if (s == j) {
              found = mid;
              break;
            }
            if (s < j)
              lo = mid + 1;
            else
              hi = mid - 1;
          }
        }
        if (found >= 0) {
          Law::copy(old_hist, found, new_hist, k);
          new_overlap(k) = old_overlap(found);
        } else {
          Law::reset(new_hist, k);
          new_overlap(k) = 0;
          restore_bond_state<Law>(new_hist, k, memory, gid, i, j);
        }
      });
  exec.fence();
}

}  // namespace dem
