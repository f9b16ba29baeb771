// The cylindrical sample of an engine (SPEC 8): the axis and platen heights from the walls
// named "bottom" and "top", the radius from the cylinder wall (active or not) or else the
// largest radial extent of the balls.
#pragma once

#include <optional>

#include "engine/engine.hpp"
#include "measure/measurement_sphere.hpp"

namespace dem {

std::optional<CylinderSample> cylinder_sample(const Engine& engine);

// Mean solid fraction and coordination of the two SPEC 8 measurement spheres.
struct SphereAverages {
  double solid_fraction = 0, coordination = 0;
};
SphereAverages sphere_averages(const Engine& engine, const CylinderSample& sample);

}  // namespace dem
