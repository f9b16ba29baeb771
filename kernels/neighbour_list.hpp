// Verlet half list over the 27 neighbouring cells: all pairs closer than r_i + r_j + skin,
// each held once, by the ball of the smaller global id (gid(i) < gid(j)): a pair keeps its
// orientation, and so the sign of its stored vectors, when the balls are reordered. Pairs
// come out sorted by (i, j): per-ball segments in local order, each segment sorted by j. Two
// passes (count, fill) keep it deterministic and atomic-free. Rows are the local balls; a
// ghost (ParticleViews) is a partner j only.
#pragma once

#include <algorithm>
#include <utility>
#include <vector>

#include "kernels/binning.hpp"

namespace dem {

struct PairList {
  int count = 0;
  IntView offset;  // CSR by first ball, size n + 1
  IntView first;   // i of each pair (local index)
  IntView second;  // j of each pair (gid(j) > gid(i))
};

// Distinct neighbour cells along one axis (fewer than 3 when the grid is that small).
struct AxisStencil {
  int c[3];
  int n;
};

KOKKOS_INLINE_FUNCTION AxisStencil axis_stencil(const CellGrid& g, int axis, int centre) {
  AxisStencil s{{0, 0, 0}, 0};
  for (int d = -1; d <= 1; ++d) {
    int c = centre + d;
    if (g.periodic[axis]) {
      c = g.clamp_axis(axis, c);
    } else if (c < 0 || c >= g.n[axis]) {
      continue;
    }
    // At most two cells are in before the third: compare with those explicitly.
    const bool seen = (s.n > 0 && s.c[0] == c) || (s.n > 1 && s.c[1] == c);
    if (!seen) s.c[s.n++] = c;
  }
  return s;
}

// Calls visit(j) for every j with gid(j) > gid(i) within the list cut-off of i, except
// members of i's clump (they never touch: SPEC 2).
template <class Visit>
KOKKOS_INLINE_FUNCTION void for_each_neighbour(const ParticleViews& p, const Box& box,
                                               const CellGrid& g, const Bins& bins, Real skin,
                                               int i, const Visit& visit) {
  const V3 xi = load3(p.x, i);
  const Real ri = p.radius(i);
  const int body = p.body(i);
  const GlobalId gi = p.gid(i);
  const int c0 = bins.cell_of(i);
  const int cx = c0 % g.n[0], cy = (c0 / g.n[0]) % g.n[1], cz = c0 / (g.n[0] * g.n[1]);
  const AxisStencil sx = axis_stencil(g, 0, cx), sy = axis_stencil(g, 1, cy),
                    sz = axis_stencil(g, 2, cz);
  for (int a = 0; a < sz.n; ++a)
    for (int b = 0; b < sy.n; ++b)
      for (int c = 0; c < sx.n; ++c) {
        const int cell = g.index(sx.c[c], sy.c[b], sz.c[a]);
        for (int k = bins.offset(cell); k < bins.offset(cell + 1); ++k) {
          const int j = bins.balls(k);
          if (p.gid(j) <= gi || (body >= 0 && p.body(j) == body)) continue;
          const Real cut = ri + p.radius(j) + skin;
          if (norm2(box.delta(xi, load3(p.x, j))) < cut * cut) visit(j);
        }
      }
}

template <class Exec>
PairList build_pair_list(const Exec& exec, const ParticleViews& p, const Box& box,
                         const CellGrid& grid, const Bins& bins, Real skin) {
  using Policy = Kokkos::RangePolicy<Exec>;
  const int n = p.n;
  PairList list;
  list.offset = IntView("pair_offset", n + 1);
  IntView counts("pair_counts", n);
  Kokkos::parallel_for(
      "pairs_count", Policy(exec, 0, n), KOKKOS_LAMBDA(const int i) {
        int c = 0;
        for_each_neighbour(p, box, grid, bins, skin, i, [&](int) { ++c; });
        counts(i) = c;
      });
  auto offset = list.offset;
  list.count = exclusive_scan(exec, n, counts, offset);
  list.first = IntView("pair_first", list.count);
  list.second = IntView("pair_second", list.count);
  auto first = list.first;
  auto second = list.second;
  Kokkos::parallel_for(
      "pairs_fill", Policy(exec, 0, n), KOKKOS_LAMBDA(const int i) {
        int k = offset(i);
        for_each_neighbour(p, box, grid, bins, skin, i, [&](int j) {
          first(k) = i;
          second(k) = j;
          ++k;
        });
        sort_segment(second, offset(i), offset(i + 1));
      });
  exec.fence();
  return list;
}

// Adds pairs (gid(i) < gid(j), not already present) to a list, keeping it sorted by (i, j). Host
// work: used only for the rare bonded pairs that drift beyond the list cut-off.
inline PairList add_pairs(const PairList& list, int n, std::vector<std::pair<int, int>> extra) {
  std::sort(extra.begin(), extra.end());
  auto offset = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.offset);
  auto second = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.second);
  PairList out;
  out.count = list.count + static_cast<int>(extra.size());
  out.offset = IntView("pair_offset", n + 1);
  out.first = IntView("pair_first", out.count);
  out.second = IntView("pair_second", out.count);
  auto o = Kokkos::create_mirror_view(out.offset);
  auto f = Kokkos::create_mirror_view(out.first);
  auto sec = Kokkos::create_mirror_view(out.second);
  std::size_t e = 0;
  int k = 0;
  for (int i = 0; i < n; ++i) {
    o(i) = k;
    int q = list.count > 0 ? offset(i) : 0;
    const int end = list.count > 0 ? offset(i + 1) : 0;
    while (q < end || (e < extra.size() && extra[e].first == i)) {
      const bool take_extra =
          e < extra.size() && extra[e].first == i && (q >= end || extra[e].second < second(q));
      f(k) = i;
      sec(k) = take_extra ? extra[e++].second : second(q++);
      ++k;
    }
  }
  o(n) = k;
  Kokkos::deep_copy(out.offset, o);
  Kokkos::deep_copy(out.first, f);
  Kokkos::deep_copy(out.second, sec);
  return out;
}

// For each stored ball (local and ghost: `n` = ParticleViews::stored()), the pairs in which it
// is the second member, in ascending pair order: the per-ball gather sums them in this fixed
// order.
struct ReverseIndex {
  IntView offset;  // size n + 1
  IntView pairs;
};

template <class Exec>
ReverseIndex build_reverse_index(const Exec& exec, int n, const PairList& list) {
  using Policy = Kokkos::RangePolicy<Exec>;
  ReverseIndex r{IntView("rev_offset", n + 1), IntView("rev_pairs", list.count)};
  IntView counts("rev_counts", n);
  auto second = list.second;
  Kokkos::parallel_for(
      "rev_count", Policy(exec, 0, list.count),
      KOKKOS_LAMBDA(const int k) { Kokkos::atomic_fetch_add(&counts(second(k)), 1); });
  auto offset = r.offset;
  exclusive_scan(exec, n, counts, offset);
  Kokkos::deep_copy(exec, counts, 0);
  auto pairs = r.pairs;
  Kokkos::parallel_for(
      "rev_fill", Policy(exec, 0, list.count), KOKKOS_LAMBDA(const int k) {
        const int j = second(k);
        pairs(offset(j) + Kokkos::atomic_fetch_add(&counts(j), 1)) = k;
      });
  sort_rows(exec, n, offset, pairs);
  exec.fence();
  return r;
}

}  // namespace dem
