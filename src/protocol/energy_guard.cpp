#include "protocol/energy_guard.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace dem {

std::optional<std::string> KineticEnergyGuard::check(double kinetic, double stored,
                                                     std::optional<double> supplied) {
  if (!(max_growth_ > 0)) return std::nullopt;
  ++records_;
  std::optional<std::string> verdict;
  const bool created = !supplied || kinetic + stored > *supplied;
  if (records_ > 2 * window_ && kinetic > stored && created) {
    const double low = *std::min_element(recent_.begin(), recent_.end());
    if (kinetic > max_growth_ * low)
      verdict = fmt::format(
          "the kinetic energy grew from {:.4g} J to {:.4g} J within {} history records and now "
          "exceeds the {:.4g} J stored in the contacts{} (run.max_kinetic_growth = {:.4g})",
          low, kinetic, recent_.size(), stored,
          supplied
              ? fmt::format(" and the {:.4g} J the walls and the initial state put in", *supplied)
              : "",
          max_growth_);
  }
  recent_.push_back(kinetic);
  if (static_cast<int>(recent_.size()) > window_) recent_.pop_front();
  return verdict;
}

void BoundaryWork::add(const Engine& engine, const Measurements& m) {
  const auto& walls = engine.walls();
  const bool first = s_.load.empty();
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const WallState& ws = walls[w];
    const double coordinate =
        ws.type == kCylinder
            ? -ws.radius
            : ws.point[0] * ws.normal[0] + ws.point[1] * ws.normal[1] + ws.point[2] * ws.normal[2];
    const double load = m.walls[w].normal;
    if (!first) {
      const double dw = 0.5 * (s_.load[w] + load) * (coordinate - s_.coordinate[w]);
      s_.net += dw;
      s_.absolute += std::abs(dw);
    }
    if (first) {
      s_.load.push_back(load);
      s_.coordinate.push_back(coordinate);
    } else {
      s_.load[w] = load;
      s_.coordinate[w] = coordinate;
    }
  }
}

}  // namespace dem
