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

TimestepChoice choose_timestep(Engine& engine, const TimestepSettings& settings, bool conservative);

}  // namespace dem
