// Test helper: two balls approaching head-on at 0.05 m/s each, run through the main stage at
// dt = t_c / 25 with a history record at every step (issue 33.3).
#pragma once

#include <cmath>
#include <numbers>

#include "support/scene_engine.hpp"

namespace dem::test {

struct Impact {
  static constexpr double kR = 1e-3, kK = 1e7, kV = 0.05;
  Scene scene = ball_scene(kR, kK, 0.0);
  StageRecords rec;
  double e0 = 0;  // J, initial kinetic energy
  Impact() {
    const double m = scene.material.density * 4.0 / 3.0 * std::numbers::pi * kR * kR * kR;
    scene.timestep.fixed = std::numbers::pi * std::sqrt(0.5 * m / kK) / 25.0;
    scene.run.history_every = 1;
    scene.run.steps = 60;
    e0 = m * kV * kV;
  }
  void run() {
    auto e = scene_engine(
        scene,
        BallInput{{{-kR - 2e-8, 0, 0}, {kR + 2e-8, 0, 0}}, {kR, kR}, {{kV, 0, 0}, {-kV, 0, 0}}});
    run_stage(*e, scene, rec);
  }
};

}  // namespace dem::test
