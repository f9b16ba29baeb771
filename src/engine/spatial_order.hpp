// Reorders balls by grid cell so that balls close in space are close in memory, and so that
// contiguous index ranges are slabs: the pair kernel reads the other ball's state at random,
// locality decides how many of those reads hit the cache, and the threads of a kernel take
// contiguous index ranges (halves on small packs, chunks on large ones: kernels/
// schedule.hpp), so slabs across the longest axis give them the smallest shared surface
// (cache lines written by one thread and read by the other). Measured on the peer
// scene at 1e4 balls, 2 threads: 25.4 M particle-steps/s against 17.5 with a Morton order.
#pragma once

#include "engine/engine.hpp"

namespace dem {

// Sorts balls in place by cell (edge `cell`, m) in row-major order with the longest axis of
// the balls' bounding box slowest and the shortest fastest. Stable, so balls of one cell keep
// their input order; deterministic on every platform.
void sort_spatially(BallInput& balls, double cell);

}  // namespace dem
