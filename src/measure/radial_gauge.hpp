// Radial strain gauges (SPEC 8, study section 4.4): balls on the circumference of a
// cylindrical sample within a band around mid-height. Gauge strain = change of the ball's
// radial distance from the axis / its initial radial distance; bulk radial strain e11 =
// mean over the gauges (extension positive, Eq. 5.18). Host-side, on Engine::positions().
#pragma once

#include <optional>
#include <stdexcept>
#include <vector>

#include "measure/measurement_sphere.hpp"

namespace dem {

struct GaugeOptions {
  // Gauge thickness = band height / sample height (SPEC 8: 0.8 recommended; 0.1 gives about
  // 4 % error, 0.8 about 1 %). Centres with |z - mid-height| <= thickness x height / 2.
  double thickness = 0.8;
  // Lateral wall radius, when the sample still has one: the gauges are then the balls
  // touching it (radial distance + radius >= wall radius - touch_tolerance).
  std::optional<double> wall_radius;
  double touch_tolerance = 0;  // m
  // Without a wall: the outermost balls, radial distance > R_s - shell, with R_s = the
  // largest (radial distance + radius) in the band and shell <= 0 meaning one mean ball
  // diameter (of the balls in the band).
  double shell = 0;  // m
};

// A sample with no ball to put a gauge on (a handful of balls, all on the axis).
struct NoGaugeBalls : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class RadialGauges {
 public:
  // Picks the gauge balls from the positions and radii at the start of the measurement; the
  // axis is the sample's (fixed from then on). Ball indices are those of Engine::positions(),
  // which do not change during a run. Throws when no ball qualifies.
  RadialGauges(const std::vector<Vec3>& x, const std::vector<double>& r, const CylinderSample& s,
               const GaugeOptions& options = {});

  const std::vector<int>& balls() const { return balls_; }               // indices into positions()
  const std::vector<double>& initial_distance() const { return rho0_; }  // m

  // Strain of each gauge, (rho - rho0) / rho0, in balls() order.
  std::vector<double> strains(const std::vector<Vec3>& x) const;
  // Bulk radial strain e11: the mean gauge strain. With `contacts` (per ball, as
  // Engine::contact_counts) gauges without any contact are left out: a ball that has left
  // the specimen (popped out of a bond-free surface, round a platen rim) no longer measures
  // it, and one such ball 100 mm away would dominate the mean.
  double strain(const std::vector<Vec3>& x, const std::vector<int>* contacts = nullptr) const;
  // Gauges with at least one contact (per ball, as Engine::contact_counts): when it reaches 0
  // the radial strain reads 0 and no longer measures the sample (SPEC 11: such rows are not
  // comparable with the study).
  int in_contact(const std::vector<int>& contacts) const;

 private:
  double distance(const Vec3& p) const;  // radial distance from the axis

  double axis_x_, axis_y_;
  std::vector<int> balls_;
  std::vector<double> rho0_;
};

}  // namespace dem
