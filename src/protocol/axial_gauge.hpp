// Axial strain of a main stage (SPEC 8), extension positive: from the top/bottom platen gap,
// or from the periodic box length along z when there are no platens.
#pragma once

#include "engine/engine.hpp"

namespace dem {

class AxialStrainGauge {
 public:
  explicit AxialStrainGauge(const Engine& engine);
  explicit AxialStrainGauge(double length0) : length0_(length0) {}  // m, resumed
  double length0() const { return length0_; }
  double strain(const Engine& engine) const;
  bool available() const { return length0_ > 0; }

 private:
  double length(const Engine& engine) const;
  double length0_ = 0;
};

// Whether the engine has both platens ("top" and "bottom").
bool has_platens(const Engine& engine);

}  // namespace dem
