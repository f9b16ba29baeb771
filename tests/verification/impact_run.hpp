// Test helper: one impact of a verification scene (configs/verification/), built the way
// `dem run` builds it (placed balls, the scene's timestep), stepped on the serial backend
// until the contact that `overlap(positions)` measures has opened again.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "protocol/timestep_choice.hpp"
#include "run/specimen_stage.hpp"
#include "scene/load_scene.hpp"

namespace dem::test {

inline std::string verification_scene(const char* name) {
  return std::string(DEM_CONFIGS_DIR) + "/verification/" + name;
}

struct ImpactResult {
  std::vector<Vec3> v, w;                // m/s, rad/s: velocities and spins after the contact
  std::vector<Vec3> x_touch, x_release;  // m, positions at the first and the last step
  double duration = 0;                   // s, whole steps with the contact closed
  double max_overlap = 0;                // m
  bool touched = false;
};

template <class Overlap>
ImpactResult run_impact(const Scene& scene, Overlap overlap) {
  SpecimenBuild b =
      build_specimen(scene, engine_setup(scene, Backend::Serial), [](const std::string&) {});
  Engine& e = *b.engine;
  choose_timestep(e, scene.timestep, false);
  ImpactResult r;
  std::int64_t steps = 0;
  for (std::int64_t s = 0; s < scene.run.steps; ++s) {
    e.cycle(1);
    std::vector<Vec3> x = e.positions();
    const double u = overlap(x);
    if (u > 0) {
      if (!r.touched) r.x_touch = x;
      r.touched = true, ++steps;
      r.max_overlap = std::max(r.max_overlap, u);
    } else if (r.touched) {
      r.x_release = std::move(x);
      break;
    }
  }
  EXPECT_TRUE(r.touched) << scene.source << ": the balls never touched";
  EXPECT_LT(steps, scene.run.steps) << scene.source << ": the contact had not opened";
  r.duration = static_cast<double>(steps) * e.timestep();
  r.v = e.velocities();
  r.w = e.angular_velocities();
  return r;
}

// Ball 0 against a platen z = 0 with normal +z.
inline ImpactResult run_wall_impact(const Scene& s) {
  const double r = s.balls.at(0).radius;
  return run_impact(s, [r](const std::vector<Vec3>& x) { return r - x[0][2]; });
}

// Balls 0 and 1 (one radius) approaching along x.
inline ImpactResult run_pair_impact(const Scene& s) {
  const double r = s.balls.at(0).radius;
  return run_impact(s, [r](const std::vector<Vec3>& x) {
    const double dx = x[1][0] - x[0][0], dy = x[1][1] - x[0][1], dz = x[1][2] - x[0][2];
    return 2 * r - std::sqrt(dx * dx + dy * dy + dz * dz);
  });
}

inline double ball_mass(const Scene& s, double r) {
  return s.material.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

}  // namespace dem::test
