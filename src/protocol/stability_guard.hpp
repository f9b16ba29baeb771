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

  // Once the stage's timestep is chosen: the Burgers elements' dt K/C.
  void check_start(const Engine& engine, const Scene& scene);
  // At every history record: non-finite measurements, the largest overlap and the timestep
  // against the critical estimate of the current contacts.
  void check_record(Engine& engine, const Measurements& m);
  // A tripped check `name`: throws UnstableRun ("stop"), or warns once per name ("warn").
  void trip(const std::string& name, const std::string& message);

  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  const RunSettings& run_;
  std::set<std::string> warned_;
  std::vector<std::string> warnings_;
};

}  // namespace dem
