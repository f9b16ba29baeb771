#include "protocol/compress_protocol.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace dem {

double confining_stress(const RunSettings& run) {
  return run.deviator_stress * (run.stress_ratio - 1.0 / 3.0);
}

std::vector<ServoTarget> servo_targets(const Scene& scene) {
  std::vector<ServoTarget> targets;
  const bool triaxial = scene.run.deviator_stress > 0;
  const double p = confining_stress(scene.run);
  for (const WallSettings& w : scene.walls) {
    if (triaxial && (w.name == "top" || w.name == "lateral"))
      targets.push_back({w.name, w.name == "top" ? scene.run.deviator_stress + p : p,
                         w.servo_relaxation, w.servo_max_speed});
    else if (w.servo_stress)
      targets.push_back({w.name, *w.servo_stress, w.servo_relaxation, w.servo_max_speed});
  }
  return targets;
}

namespace {
// The load of a servo-controlled creep test is on once every servo wall's stress is this
// close (relative) to its target at a history record.
constexpr double kLoadOnError = 0.05;
}  // namespace

CompressProtocol::CompressProtocol(const Scene& scene, Engine& engine)
    : scene_(scene), servo_(engine, servo_targets(scene)) {
  engine.set_strain_rate(scene.domain.strain_rate);
}

void CompressProtocol::begin(Engine& engine) {
  for (std::size_t w = 0; w < scene_.walls.size(); ++w) {
    engine.walls()[w].velocity = scene_.walls[w].velocity;
    engine.walls()[w].radial_velocity = scene_.walls[w].radial_velocity;
  }
}

void CompressProtocol::restore(const ProtocolState& state) {
  if (state.size() != 1)
    throw std::runtime_error(fmt::format(
        "checkpoint: the compress protocol's state holds {} values, 1 expected", state.size()));
  servo_.restore_error(state[0]);
}

void CompressProtocol::first_control(Engine& engine) {
  for (const WallSettings& w : scene_.walls)
    if (w.remove_at_step == 0) engine.remove_wall(w.name);
  servo_.update(engine, scene_.run.servo_every);
}

std::int64_t CompressProtocol::steps_to_control(std::int64_t done) const {
  std::int64_t steps = INT64_MAX;
  for (const WallSettings& w : scene_.walls)
    if (w.remove_at_step > done) steps = std::min(steps, w.remove_at_step - done);
  const std::int64_t every = scene_.run.servo_every;
  if (!servo_.empty()) steps = std::min(steps, every - done % every);
  return steps;
}

void CompressProtocol::control(Engine& engine, std::int64_t done) {
  for (const WallSettings& w : scene_.walls)
    if (w.remove_at_step == done) engine.remove_wall(w.name);
  if (!servo_.empty() && done % scene_.run.servo_every == 0)
    servo_.update(engine, scene_.run.servo_every);
}

bool CompressProtocol::load_on(Engine& engine) const {
  return servo_.all_within(engine, kLoadOnError);
}

}  // namespace dem
