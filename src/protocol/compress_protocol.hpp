// Protocol "compress" (SPEC 6, 7.2): the walls move at their prescribed velocities, the
// periodic box deforms at its strain rate, walls are removed at their wall.remove_at_step,
// and servo-controlled walls (wall.servo_stress, or the top platen and lateral cylinder of a
// triaxial creep test, run.deviator_stress > 0) follow their target stresses every
// run.servo_every steps. Uniaxial and triaxial creep tests and strain-controlled compression
// all run on it.
#pragma once

#include <memory>
#include <vector>

#include "protocol/protocol.hpp"
#include "protocol/servo.hpp"
#include "scene/scene.hpp"

namespace dem {

// P = q (eta - 1/3) of a triaxial creep scene (Eq. 7.1-7.2).
double confining_stress(const RunSettings& run);
// The scene's servo-controlled walls: wall.servo_stress, or the top platen (q + P) and the
// lateral cylinder (P) of a triaxial creep scene.
std::vector<ServoTarget> servo_targets(const Scene& scene);

class CompressProtocol final : public Protocol {
 public:
  // Sets the engine's box strain rate (a setting, not checkpointed: also on resume).
  CompressProtocol(const Scene& scene, Engine& engine);
  static std::unique_ptr<Protocol> make(const Scene& scene, Engine& engine) {
    return std::make_unique<CompressProtocol>(scene, engine);
  }

  void begin(Engine& engine) override;
  void restore(const ProtocolState& state) override;
  void first_control(Engine& engine) override;
  std::int64_t steps_to_control(std::int64_t done) const override;
  void control(Engine& engine, std::int64_t done) override;
  bool load_on(Engine& engine) const override;
  double control_error() const override { return servo_.relative_error(); }
  ProtocolState state() const override { return {servo_.relative_error()}; }

 private:
  const Scene& scene_;
  WallServo servo_;
};

}  // namespace dem
