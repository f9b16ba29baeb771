// Stability guard on the kinetic energy of a main stage (run.max_kinetic_growth): a
// quasi-static test keeps its kinetic energy far below the elastic energy stored in its
// contacts; a numerical blow-up (energy created by the integration, e.g. a contact law stepped
// beyond its stable range) shows as kinetic energy that both exceeds the stored energy and
// has grown more than `max_growth` times within the last `window` history records. The first
// 2 x `window` records (the start-up transient of a test from rest) are not judged.
#pragma once

#include <deque>
#include <optional>
#include <string>
#include <vector>

namespace dem {

class KineticEnergyGuard {
 public:
  KineticEnergyGuard(double max_growth, int window = 10)
      : max_growth_(max_growth), window_(window) {}
  // Called at every history record; a message naming the numbers when the guard trips.
  std::optional<std::string> check(double kinetic, double stored);

  // Its memory, for checkpoints: records judged so far and the recent kinetic energies.
  int records() const { return records_; }
  std::vector<double> recent() const { return {recent_.begin(), recent_.end()}; }
  void restore(int records, const std::vector<double>& recent) {
    records_ = records;
    recent_.assign(recent.begin(), recent.end());
  }

 private:
  double max_growth_;
  int window_;
  int records_ = 0;
  std::deque<double> recent_;
};

}  // namespace dem
