// Laboratory readings of a cylindrical specimen between platens "bottom" and "top" during
// the main stage (SPEC 8): radial strain from gauge balls, axial strain from the platens,
// volumetric H = 2 e11 + e33 and distortional E = e33 - H/3 strain (extension positive,
// Eq. 5.18), and the two measurement spheres (lower and upper part: porosity, coordination).
#pragma once

#include <optional>

#include "engine/engine.hpp"
#include "measure/measurement_sphere.hpp"
#include "measure/radial_gauge.hpp"

namespace dem {

struct SampleReading {
  double radial_strain = 0, volumetric_strain = 0, distortional_strain = 0;
  int gauges = 0, gauges_in_contact = 0;  // radial gauge balls, and those with a contact
  SphereMeasurement lower, upper;
};

class SampleGauges {
 public:
  // Attaches to the engine's current state; nullopt without both platens. The sample
  // radius is the cylinder wall's (active or not) when there is one, else the largest
  // radial extent of the balls.
  static std::optional<SampleGauges> attach(const Engine& engine, double gauge_thickness);

  SampleReading read(const Engine& engine, double axial_strain) const;
  const RadialGauges& gauges() const { return gauges_; }

 private:
  SampleGauges(RadialGauges g, std::array<MeasurementSphere, 2> s)
      : gauges_(std::move(g)), spheres_(std::move(s)) {}
  RadialGauges gauges_;
  std::array<MeasurementSphere, 2> spheres_;
};

}  // namespace dem
