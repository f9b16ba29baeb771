// The communication seam (issue 35; the pattern of ExaMiniMD's Comm and Cabana's halo and
// migrate): what a run split over processes combines between them. The engine computes every
// reduction it reports (measurements, wall loads for the servo, the guards' overlap and
// fall-through checks, the critical timestep) as this process's part and combines the parts
// here, element by element in rank order, so that the result does not depend on which
// process finishes first. Only the serial implementation exists: one process holds every
// ball and each combination returns its input. The distributed one (ghost exchange,
// migration of balls between processes, MPI reductions) is its own issue.
#pragma once

#include <cstdint>
#include <span>

#include "kernels/types.hpp"

namespace dem {

// A value and where it is: the ball (global id) or other item of an extreme. Ties go to the
// smaller id.
struct ValueAt {
  double value = 0;
  GlobalId id = -1;
};

class Comm {
 public:
  virtual ~Comm() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // Each element replaced by its sum (max, min) over every process.
  virtual void sum(std::span<double> values) const = 0;
  virtual void max(std::span<double> values) const = 0;
  virtual std::int64_t sum(std::int64_t value) const = 0;
  // The largest (smallest) value over every process and where it is.
  virtual ValueAt max_at(ValueAt local) const = 0;
  virtual ValueAt min_at(ValueAt local) const = 0;
};

// One process, every ball: each combination is its input.
class SerialComm final : public Comm {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  void sum(std::span<double>) const override {}
  void max(std::span<double>) const override {}
  std::int64_t sum(std::int64_t value) const override { return value; }
  ValueAt max_at(ValueAt local) const override { return local; }
  ValueAt min_at(ValueAt local) const override { return local; }
};

}  // namespace dem
