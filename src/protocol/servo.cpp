#include "protocol/servo.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dem {

WallServo::WallServo(const Engine& engine, std::vector<ServoTarget> targets)
    : targets_(std::move(targets)) {
  for (const ServoTarget& t : targets_) {
    const int w = engine.wall_index(t.wall);
    if (w < 0) throw std::invalid_argument("servo: no wall named '" + t.wall + "'");
    if (!(t.relaxation > 0 && t.relaxation <= 1))
      throw std::invalid_argument("servo: relaxation factor must be in (0, 1]");
    if (!(t.max_speed > 0)) throw std::invalid_argument("servo: maximum speed must be > 0");
    index_.push_back(w);
  }
}

void WallServo::set_stress(const std::string& wall, double stress) {
  for (ServoTarget& t : targets_)
    if (t.wall == wall) t.stress = stress;
}

void WallServo::update(Engine& engine, std::int64_t steps) {
  if (targets_.empty()) return;
  const std::vector<WallLoad> loads = engine.wall_loads();
  const double interval = engine.timestep() * static_cast<double>(std::max<std::int64_t>(steps, 1));
  error_ = 0;
  for (std::size_t q = 0; q < targets_.size(); ++q) {
    const ServoTarget& t = targets_[q];
    WallState& w = engine.walls()[index_[q]];
    if (!w.active) continue;
    const WallLoad& load = loads[index_[q]];
    const double contacts = std::max(load.contacts, 1);
    const double gain = t.relaxation * load.area / (w.law.kn * contacts * interval);
    const double excess = load.stress - t.stress;
    const double speed = std::clamp(gain * excess, -t.max_speed, t.max_speed);
    if (w.type == kPlaten) {
      // Over-stressed (excess > 0): move against the inward normal, out of the sample.
      for (int a = 0; a < 3; ++a) w.velocity[a] = -speed * w.normal[a];
    } else {
      w.radial_velocity = speed;
    }
    const double err = t.stress > 0 ? std::abs(excess) / t.stress : std::abs(excess);
    error_ = std::max(error_, err);
  }
}

bool WallServo::all_within(Engine& engine, double tolerance) const {
  if (targets_.empty()) return true;
  const std::vector<WallLoad> loads = engine.wall_loads();
  for (std::size_t q = 0; q < targets_.size(); ++q) {
    const ServoTarget& t = targets_[q];
    if (!engine.walls()[index_[q]].active || !(t.stress > 0)) continue;
    if (std::abs(loads[index_[q]].stress - t.stress) > tolerance * t.stress) return false;
  }
  return true;
}

}  // namespace dem
