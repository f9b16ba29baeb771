#include "protocol/axial_gauge.hpp"

namespace dem {

bool has_platens(const Engine& engine) {
  return engine.wall_index("top") >= 0 && engine.wall_index("bottom") >= 0;
}

AxialStrainGauge::AxialStrainGauge(const Engine& engine) { length0_ = length(engine); }

// Signed, so that platens which passed each other give a strain below -1, not a plausible one.
double AxialStrainGauge::length(const Engine& engine) const {
  if (has_platens(engine)) return engine.platen_separation();
  return engine.box_length()[2];
}

double AxialStrainGauge::strain(const Engine& engine) const {
  return length0_ > 0 ? (length(engine) - length0_) / length0_ : 0.0;
}

}  // namespace dem
