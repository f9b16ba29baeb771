// Stability guard on the kinetic energy of a main stage (run.max_kinetic_growth): a
// quasi-static test keeps its kinetic energy far below the elastic energy stored in its
// contacts; a numerical blow-up (energy created by the integration, e.g. a contact law stepped
// beyond its stable range) shows as kinetic energy that both exceeds the stored energy and
// has grown more than `max_growth` times within the last `window` checks (every history
// record and every 100 steps between them, src/protocol/stage_runner.cpp). The first 2 x `window`
// checks (the start-up transient of a test from rest, at most 2,000 steps) are not judged.
// Where the energy put in from outside is known (BoundaryWork), the guard also requires the
// balls to hold more energy (kinetic + stored) than the initial state and all the work of the
// walls can account for: a specimen that collapses (tertiary creep, failure) turns the
// platen's work into kinetic energy and is not a numerical instability.
#pragma once

#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "engine/engine.hpp"

namespace dem {

class KineticEnergyGuard {
 public:
  KineticEnergyGuard(double max_growth, int window = 10)
      : max_growth_(max_growth), window_(window) {}
  // Called at every history record; a message naming the numbers when the guard trips.
  // `supplied` (J): the most energy the balls can have received (initial energy plus the
  // absolute work of the walls), when known.
  std::optional<std::string> check(double kinetic, double stored,
                                   std::optional<double> supplied = std::nullopt);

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

// Work done on the balls by the walls, record by record (trapezoidal rule): a platen's
// compressive normal load times its inward displacement, the cylinder's load times the
// decrease of its radius. Wall shear forces do no work on walls that only move normally.
class BoundaryWork {
 public:
  struct State {
    double net = 0, absolute = 0;          // J: sum of the increments, and of their magnitudes
    std::vector<double> load, coordinate;  // N, m: per wall at the last record
  };
  // The first call only takes the walls' loads and positions.
  void add(const Engine& engine, const Measurements& m);
  const State& state() const { return s_; }
  void restore(State s) { s_ = std::move(s); }

 private:
  State s_;
};

}  // namespace dem
