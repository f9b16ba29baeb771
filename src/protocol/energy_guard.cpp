#include "protocol/energy_guard.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace dem {

std::optional<std::string> KineticEnergyGuard::check(double kinetic, double stored) {
  if (!(max_growth_ > 0)) return std::nullopt;
  ++records_;
  std::optional<std::string> verdict;
  if (records_ > 2 * window_ && kinetic > stored) {
    const double low = *std::min_element(recent_.begin(), recent_.end());
    if (kinetic > max_growth_ * low)
      verdict = fmt::format(
          "the kinetic energy grew from {:.4g} J to {:.4g} J within {} history records and now "
          "exceeds the {:.4g} J stored in the contacts (run.max_kinetic_growth = {:.4g})",
          low, kinetic, recent_.size(), stored, max_growth_);
  }
  recent_.push_back(kinetic);
  if (static_cast<int>(recent_.size()) > window_) recent_.pop_front();
  return verdict;
}

}  // namespace dem
