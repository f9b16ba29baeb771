// Reorders balls along a space-filling (Morton) curve of grid cells so that balls close in
// space are close in memory: the pair kernel reads the other ball's state at random, and
// locality decides how many of those reads hit the cache.
#pragma once

#include "engine/engine.hpp"

namespace dem {

// Sorts balls in place by the Morton code of their cell (edge `cell`, m). Stable, so equal
// codes keep their input order; deterministic on every platform.
void sort_spatially(BallInput& balls, double cell);

}  // namespace dem
