// Main stage of the "compress" protocol: walls move at their prescribed velocities (or under
// servo control, SPEC 6) and the periodic box deforms at its strain rate until the step,
// time or axial-strain limit.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "engine/engine.hpp"
#include "protocol/servo.hpp"
#include "protocol/timestep_choice.hpp"
#include "scene/scene.hpp"

namespace dem {

// Axial strain, extension positive (SPEC 8): from the top/bottom platen gap, or from the
// periodic box length along z when there are no platens.
class AxialStrainGauge {
 public:
  explicit AxialStrainGauge(const Engine& engine);
  double strain(const Engine& engine) const;
  bool available() const { return length0_ > 0; }

 private:
  double length(const Engine& engine) const;
  double length0_ = 0;
};

struct MainStageReport {
  std::int64_t steps = 0;
  double simulated_time = 0;  // s
  double axial_strain = 0;
  std::string stop_reason;
  TimestepChoice timestep;
  double servo_error = 0;  // relative stress error of the servo-controlled walls at the end
};

// P = q (eta - 1/3) of a triaxial creep scene (Eq. 7.1-7.2).
double confining_stress(const RunSettings& run);
// The scene's servo-controlled walls: wall.servo_stress, or the top platen (q + P) and the
// lateral cylinder (P) of a triaxial creep scene.
std::vector<ServoTarget> servo_targets(const Scene& scene);

using Recorder = std::function<void(Engine&, const Measurements&, double axial_strain)>;

// `record` is called at step 0 of the stage and every run.history_every steps, and at the
// last step. Throws UnstableRun when the numerics fail.
MainStageReport run_main_stage(Engine& engine, const Scene& scene, const Recorder& record);

struct UnstableRun : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace dem
