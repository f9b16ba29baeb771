// Deterministic reductions: fixed-size chunks summed serially in index order, then the
// chunk partials summed on the host in chunk order. The result does not depend on the
// backend or the thread count (ARCHITECTURE.md, Kernels).
#pragma once

#include <array>

#include "kernels/types.hpp"

namespace dem {

inline constexpr int kReduceChunk = 2048;

// term(k, double* out) adds item k's M contributions into out[0..M).
template <int M, class Exec, class Term>
std::array<double, M> chunked_sum(const Exec& exec, int n, const Term& term) {
  std::array<double, M> total{};
  if (n <= 0) return total;
  const int chunks = (n + kReduceChunk - 1) / kReduceChunk;
  Kokkos::View<double**, Kokkos::LayoutRight, MemSpace> partial("partial_sums", chunks, M);
  Kokkos::parallel_for(
      "chunked_sum", Kokkos::RangePolicy<Exec>(exec, 0, chunks), KOKKOS_LAMBDA(const int c) {
        double acc[M];
        for (int q = 0; q < M; ++q) acc[q] = 0.0;
        const int end = (c + 1) * kReduceChunk < n ? (c + 1) * kReduceChunk : n;
        for (int k = c * kReduceChunk; k < end; ++k) term(k, acc);
        for (int q = 0; q < M; ++q) partial(c, q) = acc[q];
      });
  auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), partial);
  for (int c = 0; c < chunks; ++c)
    for (int q = 0; q < M; ++q) total[q] += host(c, q);
  return total;
}

// The smallest value(k) over k < n and an index that has it (the lower of two tied
// candidates within a thread; Kokkos' MinLoc joins the threads'). {value, index}.
struct MinAt {
  double value;
  int index;
};
template <class Exec, class Value>
MinAt parallel_min_at(const Exec& exec, int n, const Value& value) {
  using Loc = Kokkos::MinLoc<double, int>;
  typename Loc::value_type best;
  Kokkos::parallel_reduce(
      "parallel_min_at", Kokkos::RangePolicy<Exec>(exec, 0, n),
      KOKKOS_LAMBDA(const int k, typename Loc::value_type& acc) {
        const double x = value(k);
        if (x < acc.val || (x == acc.val && k < acc.loc)) {
          acc.val = x;
          acc.loc = k;
        }
      },
      Loc(best));
  exec.fence();
  return {best.val, best.loc};
}

// Maximum is order independent, so Kokkos' own reduction is deterministic here.
template <class Exec, class Value>
double parallel_max(const Exec& exec, int n, const Value& value) {
  double result = 0.0;
  if (n <= 0) return result;
  Kokkos::parallel_reduce(
      "parallel_max", Kokkos::RangePolicy<Exec>(exec, 0, n),
      KOKKOS_LAMBDA(const int k, double& m) {
        const double x = value(k);
        if (x > m) m = x;
      },
      Kokkos::Max<double>(result));
  return result;
}

}  // namespace dem
