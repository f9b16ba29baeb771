// The stability guard of the main stage, always on: non-finite values, overlaps beyond
// run.max_overlap of a radius, a timestep above the current critical estimate, Burgers
// elements stepped beyond run.max_burgers_step = dt K/C, and (protocol/energy_guard.hpp)
// kinetic energy that grows without external work. A tripped check names the quantity, the
// step and time, where (balls, wall, element) and the key to change; with run.guard = "stop"
// it ends the run as unstable (UnstableRun, exit 3), with "warn" it prints one warning per
// check and goes on. Non-finite values always stop: nothing after them is meaningful.
// Costs one reduction over the pairs and one over balls per wall, plus the critical-step
// estimate, at each history record.
#pragma once

#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/engine.hpp"
#include "scene/scene.hpp"

namespace dem {

struct UnstableRun : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// dt K/C of each Burgers element of the scene's contact law (SPEC 5.4), largest first:
// "tension Kelvin" etc. with the value. Empty for the linear law.
struct BurgersStepRatio {
  std::string element;  // e.g. "contact.burgers.tension kk/ck"
  double ratio = 0;     // dt K / C
};
std::vector<BurgersStepRatio> burgers_step_ratios(const Scene& scene, double dt);

class StabilityGuard {
 public:
  explicit StabilityGuard(const RunSettings& run) : run_(run) {}
  // Messages count steps and time from here (the main stage's start; default: the engine's).
  void count_from(std::int64_t step, double time) { start_step_ = step, start_time_ = time; }

  // Once the stage's timestep is chosen: the Burgers elements' dt K/C.
  void check_start(const Engine& engine, const Scene& scene);
  // At every guard check: non-finite measurements, the largest overlap and the timestep
  // against the critical estimate of the current contacts. `energy_created`: the balls hold
  // more energy than was supplied (the overlap's hint then names an instability).
  void check_record(Engine& engine, const Measurements& m, bool energy_created = false);
  // A tripped check `name`: throws UnstableRun ("stop"), or warns once per name ("warn").
  void trip(const std::string& name, const std::string& message);

  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  const RunSettings& run_;
  std::int64_t start_step_ = 0;
  double start_time_ = 0;
  std::set<std::string> warned_;
  std::vector<std::string> warnings_;
};

}  // namespace dem
