// Servo control of walls (SPEC 6, Eq. 3.31-3.35): each update sets the wall velocity
//   v = G (sigma_measured - sigma_required),  G = alpha A / (kn Nc dt_update),
// with kn the wall's contact stiffness, Nc its contact count (at least 1, so a wall that
// touches nothing approaches at the speed cap), A its area and dt_update the time between
// updates; |v| is capped at the maximum speed. A platen moves along its inward normal
// (outwards while over-stressed), the cylinder changes its radius.
#pragma once

#include <string>
#include <vector>

#include "engine/engine.hpp"

namespace dem {

struct ServoTarget {
  std::string wall;
  double stress = 0;        // Pa, compressive target
  double relaxation = 0.5;  // alpha, (0, 1]
  double max_speed = 0.5;   // m/s
};

class WallServo {
 public:
  WallServo(const Engine& engine, std::vector<ServoTarget> targets);

  // Sets the velocities of the controlled walls from their current loads; `steps` is the
  // number of steps until the next update. Inactive (removed) walls are left alone.
  void update(Engine& engine, std::int64_t steps);
  // Largest |sigma_measured - sigma_required| / sigma_required over the targets at the
  // last update (absolute, in Pa, where the target is 0).
  double relative_error() const { return error_; }
  // Every active wall with a target stress > 0 carries it within `tolerance` (relative)
  // now; true without such walls.
  bool all_within(Engine& engine, double tolerance) const;
  bool empty() const { return targets_.empty(); }
  const std::vector<ServoTarget>& targets() const { return targets_; }
  void set_stress(const std::string& wall, double stress);
  void restore_error(double error) { error_ = error; }

 private:
  std::vector<ServoTarget> targets_;
  std::vector<int> index_;
  double error_ = 0;
};

}  // namespace dem
