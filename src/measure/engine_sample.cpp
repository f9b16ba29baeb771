#include "measure/engine_sample.hpp"

#include <algorithm>
#include <cmath>

namespace dem {

std::optional<CylinderSample> cylinder_sample(const Engine& engine) {
  const int top = engine.wall_index("top"), bottom = engine.wall_index("bottom");
  if (top < 0 || bottom < 0 || engine.ball_count() == 0) return std::nullopt;
  const auto& walls = engine.walls();
  CylinderSample s;
  s.axis_x = walls[bottom].point[0];
  s.axis_y = walls[bottom].point[1];
  s.z_bottom = std::min(walls[bottom].point[2], walls[top].point[2]);
  s.z_top = std::max(walls[bottom].point[2], walls[top].point[2]);
  for (const WallState& w : walls)
    if (w.type == kCylinder) s.radius = w.radius;
  if (!(s.radius > 0)) {
    const std::vector<Vec3> x = engine.positions();
    const std::vector<double> r = engine.radii();
    for (std::size_t k = 0; k < x.size(); ++k)
      s.radius = std::max(s.radius, std::hypot(x[k][0] - s.axis_x, x[k][1] - s.axis_y) + r[k]);
  }
  return s;
}

SphereAverages sphere_averages(const Engine& engine, const CylinderSample& sample) {
  const std::vector<Vec3> x = engine.positions();
  const std::vector<double> r = engine.radii();
  const auto contacts = engine.contacts();
  SphereAverages a;
  for (const MeasurementSphere& s : sample_spheres(sample)) {
    const SphereMeasurement m = s.measure(x, r, contacts);
    a.solid_fraction += 0.5 * m.solid_fraction;
    a.coordination += 0.5 * m.coordination;
  }
  return a;
}

}  // namespace dem
