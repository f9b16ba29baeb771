// How the per-step kernels (pair forces, per-ball step) split their items over threads.
// Static halves suit packs whose per-thread share stays in that core's cache from one step
// to the next (about 1e3 balls); on larger packs, which stream from the shared L3 or from
// memory anyway, the threads take chunks as they finish (work stealing), so a core that is
// slower than the other (docs/performance.md, the second core) does not hold it at every
// barrier. Every item writes only its own outputs and the only reduction is a maximum, so
// the results are the same bits under either split.
#pragma once

#include "kernels/types.hpp"

namespace dem {

inline constexpr int kStealMinBalls = 4096;

inline bool steal_work(int balls) { return balls >= kStealMinBalls; }

// Items [0, count) in chunks of `chunk`, taken by the threads in turn.
template <class Exec>
auto stealing_policy(const Exec& exec, int count, int chunk) {
  return Kokkos::RangePolicy<Exec, Kokkos::Schedule<Kokkos::Dynamic>>(exec, 0, count)
      .set_chunk_size(chunk);
}

// f(item) for items [0, count): static halves, or chunks of `chunk` items taken in turn.
template <class Exec, class F>
void for_items(const Exec& exec, const char* name, int count, bool steal, int chunk, const F& f) {
  if (steal)
    Kokkos::parallel_for(name, stealing_policy(exec, count, chunk), f);
  else
    Kokkos::parallel_for(name, Kokkos::RangePolicy<Exec>(exec, 0, count), f);
}

// The largest value of f(item, max) over items [0, count), split as for_items.
template <class Exec, class F>
double max_over_items(const Exec& exec, const char* name, int count, bool steal, int chunk,
                      const F& f) {
  double out = 0;
  if (steal)
    Kokkos::parallel_reduce(name, stealing_policy(exec, count, chunk), f, Kokkos::Max<double>(out));
  else
    Kokkos::parallel_reduce(name, Kokkos::RangePolicy<Exec>(exec, 0, count), f,
                            Kokkos::Max<double>(out));
  return out;
}

}  // namespace dem
