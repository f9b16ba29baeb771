// Persistent ball-ball contact set: the Verlet pair list plus per-pair results and the
// contact law's history. History survives a rebuild by matching each new pair (i, j)
// against the previous list (sorted, so a binary search in i's old segment), never by
// recomputing it (ARCHITECTURE.md, Storage). Arrays grow by capacity, never overflow.
#pragma once

#include "kernels/contact/bond.hpp"
#include "kernels/neighbour_list.hpp"

namespace dem {

struct PairResults {
  Vec3View force;         // N, force on the second ball of each pair
  Vec3View moment;        // N m, moment on the second ball of each pair
  Vec3View moment_first;  // N m, minus the moment on the first ball of each pair
  RealView overlap;       // m, <= 0 when apart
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
struct BallPairSum {
  V3 f{0, 0, 0}, m{0, 0, 0};
};
KOKKOS_FORCEINLINE_FUNCTION BallPairSum sum_pair_results(const PairData& set, int b) {
  BallPairSum s;
  if (set.pairs.count > 0)
    for (int k = set.pairs.offset(b); k < set.pairs.offset(b + 1); ++k) {
      s.f = s.f - load3(set.results.force, k);
      s.m = s.m - load3(set.results.moment_first, k);
    }
  for (int q = set.reverse.offset(b); q < set.reverse.offset(b + 1); ++q) {
    const int k = set.reverse.pairs(q);
    s.f = s.f + load3(set.results.force, k);
    s.m = s.m + load3(set.results.moment, k);
  }
  return s;
}

template <class Law>
struct ContactSet {
  PairList pairs;
  ReverseIndex reverse;
  PairResults results;
  typename Law::History history;
  int capacity = 0;

  void reserve(int count) {
    if (count <= capacity) return;
    const int cap = count + count / 4 + 64;
    results.force = Vec3View("pair_force", cap);
    results.moment = Vec3View("pair_moment", cap);
    results.moment_first = Vec3View("pair_moment_first", cap);
    results.overlap = RealView("pair_overlap", cap);
    history = Law::allocate(cap);
    capacity = cap;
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
