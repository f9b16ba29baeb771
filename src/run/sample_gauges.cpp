#include "run/sample_gauges.hpp"

#include <algorithm>
#include <cmath>

#include "measure/strain_measures.hpp"

namespace dem {

std::optional<SampleGauges> SampleGauges::attach(const Engine& engine, double gauge_thickness) {
  const int top = engine.wall_index("top"), bottom = engine.wall_index("bottom");
  if (top < 0 || bottom < 0) return std::nullopt;
  const auto& walls = engine.walls();
  CylinderSample s;
  s.axis_x = walls[bottom].point[0];
  s.axis_y = walls[bottom].point[1];
  s.z_bottom = std::min(walls[bottom].point[2], walls[top].point[2]);
  s.z_top = std::max(walls[bottom].point[2], walls[top].point[2]);
  const std::vector<Vec3> x = engine.positions();
  const std::vector<double> r = engine.radii();
  if (x.empty()) return std::nullopt;
  GaugeOptions options;
  options.thickness = gauge_thickness;
  for (const WallState& w : walls)
    if (w.type == kCylinder) {
      s.radius = w.radius;
      if (w.active) options.wall_radius = w.radius;
    }
  if (!(s.radius > 0))
    for (std::size_t k = 0; k < x.size(); ++k)
      s.radius = std::max(s.radius, std::hypot(x[k][0] - s.axis_x, x[k][1] - s.axis_y) + r[k]);
  return SampleGauges(RadialGauges(x, r, s, options), sample_spheres(s));
}

SampleReading SampleGauges::read(const Engine& engine, double axial_strain) const {
  const std::vector<Vec3> x = engine.positions();
  const std::vector<double> r = engine.radii();
  const auto contacts = engine.contacts();
  SampleReading out;
  out.radial_strain = gauges_.strain(x);
  out.volumetric_strain = volumetric_strain(out.radial_strain, axial_strain);
  out.distortional_strain = distortional_strain(out.radial_strain, axial_strain);
  out.lower = spheres_[0].measure(x, r, contacts);
  out.upper = spheres_[1].measure(x, r, contacts);
  return out;
}

}  // namespace dem
