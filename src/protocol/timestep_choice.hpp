// Chooses the timestep of a stage (SPEC 4): dt = safety * t_crit, or a fixed value checked
// against t_crit. The record goes into every output.
#pragma once

#include <string>

#include "engine/engine.hpp"
#include "scene/scene.hpp"

namespace dem {

struct TimestepChoice {
  double dt = 0;       // s, the step used
  double t_crit = 0;   // s, critical step estimate
  double safety = 0;   // dt / t_crit
  std::string method;  // how dt was derived
  int limiting_ball = -1;
};

// How long the chosen step must hold (until the next estimate): walls the balls can reach in
// that time count in the estimate (Engine::critical_timestep). `steps` ahead (the time follows
// from the step before the walls are counted); `unbounded`: the rest of a stage without a step
// or time limit. Neither: the walls within the neighbour skin.
struct StepHorizon {
  std::int64_t steps = 0;
  bool unbounded = false;
};

TimestepChoice choose_timestep(Engine& engine, const TimestepSettings& settings, bool conservative,
                               const StepHorizon& ahead = {});

}  // namespace dem
