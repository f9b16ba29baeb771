// Random non-overlapping placement of balls in a region (SPEC 7, steps 2-3): the count
// follows from the target porosity (Eq. 4.1) and balls are placed at a fraction of their
// final radius, ready to be expanded.
#pragma once

#include <cstdint>

#include "engine/engine.hpp"

namespace dem {

struct PackRegion {
  bool cylinder = true;
  double radius = 0;  // m, cylinder radius (axis along z through the origin)
  double height = 0;  // m, cylinder spans z in [0, height]
  Vec3 lo{0, 0, 0};   // m, box corner (box regions are periodic on all axes)
  Vec3 hi{0, 0, 0};
  double volume() const;
};

// Eq. 4.1: N = 3 V (1 - n) / (4 pi R^3), rounded to the nearest integer.
std::int64_t ball_count_for_porosity(double volume, double porosity, double radius);

struct PackRequest {
  PackRegion region;
  std::int64_t count = 0;
  double radius = 0;         // m, final mean radius
  double radius_spread = 0;  // relative half-width of a uniform distribution
  double fraction = 0.5;     // placement radius / final radius
  std::uint64_t seed = 1;
};

// Returns balls at their placement radius (fraction x final radius), in spatial (Morton)
// order. Throws when the region cannot hold them without overlap.
BallInput random_pack(const PackRequest& request);

}  // namespace dem
