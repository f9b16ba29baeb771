// `dem tradeoff SCENE --vary key.path=v1,v2,...` (docs/tradeoffs.md): runs the members as
// `dem sweep` does (one shared specimen where the key allows it), takes the most accurate
// member as the reference (or --reference VALUE) and writes DIR/tradeoff.csv and a terminal
// table: wall time, speed-up, particle-steps per second and the errors against the
// reference (axial and radial strain against time after the start-up transient, dilation
// gradient, E and nu, peak unbalanced-force ratio). tools/dem_tradeoff_plot.py draws
// DIR/tradeoff.png (error against speed-up).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "run/sweep.hpp"

namespace dem {

struct TradeoffOptions {
  SweepOptions sweep;                    // exactly one axis
  std::optional<std::string> reference;  // a value of the axis, as written on --vary
  // s of main-stage time left out of the time-series errors; < 0: a tenth of the reference's
  // simulated time.
  double transient = -1;
};

// The index of the reference member. Throws std::invalid_argument, naming the flag, when the
// axis count is not one, --reference is not one of the values, or the key has no default.
std::size_t tradeoff_reference(const TradeoffOptions& options);

// Returns the worst member exit code (as dem sweep); throws std::runtime_error when the
// reference member did not finish (nothing to compare with).
int run_tradeoff(const TradeoffOptions& options);

}  // namespace dem
