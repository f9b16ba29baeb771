// Radial strain gauges (SPEC 8); the choice of gauge balls is documented in the header.
#include "measure/radial_gauge.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dem {

RadialGauges::RadialGauges(const std::vector<Vec3>& x, const std::vector<double>& r,
                           const CylinderSample& s, const GaugeOptions& options)
    : axis_x_(s.axis_x), axis_y_(s.axis_y) {
  if (x.size() != r.size()) throw std::invalid_argument("radial gauges: x and r sizes differ");
  if (!(options.thickness > 0) || !(s.height() > 0))
    throw std::invalid_argument("radial gauges: thickness and sample height must be positive");
  const double mid = 0.5 * (s.z_bottom + s.z_top);
  const double half_band = 0.5 * options.thickness * s.height();
  std::vector<int> band;
  for (std::size_t k = 0; k < x.size(); ++k)
    if (std::abs(x[k][2] - mid) <= half_band) band.push_back(static_cast<int>(k));

  if (options.wall_radius) {
    for (int k : band)
      if (distance(x[k]) + r[k] >= *options.wall_radius - options.touch_tolerance)
        balls_.push_back(k);
  } else if (!band.empty()) {
    double outer = 0, mean_r = 0;
    for (int k : band) {
      outer = std::max(outer, distance(x[k]) + r[k]);
      mean_r += r[k];
    }
    mean_r /= static_cast<double>(band.size());
    const double shell = options.shell > 0 ? options.shell : 2.0 * mean_r;
    for (int k : band)
      if (distance(x[k]) > outer - shell) balls_.push_back(k);
  }
  if (balls_.empty()) throw NoGaugeBalls("radial gauges: no ball on the circumference");
  for (int k : balls_) {
    rho0_.push_back(distance(x[k]));
    if (!(rho0_.back() > 0)) throw NoGaugeBalls("radial gauges: a gauge ball is on the axis");
  }
}

double RadialGauges::distance(const Vec3& p) const {
  return std::hypot(p[0] - axis_x_, p[1] - axis_y_);
}

std::vector<double> RadialGauges::strains(const std::vector<Vec3>& x) const {
  std::vector<double> e(balls_.size());
  for (std::size_t g = 0; g < balls_.size(); ++g)
    e[g] = (distance(x.at(balls_[g])) - rho0_[g]) / rho0_[g];
  return e;
}

double RadialGauges::strain(const std::vector<Vec3>& x, const std::vector<int>* contacts) const {
  const std::vector<double> e = strains(x);
  double sum = 0;
  std::size_t used = 0;
  for (std::size_t g = 0; g < e.size(); ++g)
    if (!contacts || contacts->at(balls_[g]) > 0) sum += e[g], ++used;
  return used > 0 ? sum / static_cast<double>(used) : 0.0;
}

int RadialGauges::in_contact(const std::vector<int>& contacts) const {
  return static_cast<int>(
      std::count_if(balls_.begin(), balls_.end(), [&](int b) { return contacts.at(b) > 0; }));
}

}  // namespace dem
