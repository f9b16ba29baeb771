// Pack preparation used before the main stage (SPEC 7, steps 3-4): expand the randomly
// placed balls to full size and let them settle without friction, walls fixed. The
// complete preparation procedure (radius reduction, >= 4 contacts, bonding) builds on it.
#pragma once

#include <cstdint>

#include "engine/engine.hpp"
#include "protocol/timestep_choice.hpp"
#include "scene/scene.hpp"

namespace dem {

struct PackReport {
  std::int64_t balls = 0;
  std::int64_t grow_steps = 0;
  std::int64_t settle_steps = 0;
  double solid_fraction = 0;  // ball volume / region volume (overlaps counted twice)
  double coordination = 0;
  double unbalanced_ratio = 0;
  double wall_time_s = 0;
  TimestepChoice timestep;  // the last step used while packing
};

// Expands balls placed at `initial_radius_fraction` to full size over pack.grow_steps, then
// settles for pack.settle_steps with ball friction 0 and local damping pack.local_damping,
// walls and box fixed; a periodic box is then tiled pack.tile times.
PackReport grow_and_settle(Engine& engine, const Scene& scene);

}  // namespace dem
