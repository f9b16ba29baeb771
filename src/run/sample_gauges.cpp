#include "run/sample_gauges.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "measure/engine_sample.hpp"
#include "measure/strain_measures.hpp"

namespace dem {

std::optional<SampleGauges> SampleGauges::attach(const Engine& engine, double gauge_thickness) {
  const std::optional<CylinderSample> s = cylinder_sample(engine);
  if (!s) return std::nullopt;
  GaugeOptions options;
  options.thickness = gauge_thickness;
  for (const WallState& w : engine.walls())
    if (w.type == kCylinder && w.active) options.wall_radius = w.radius;
  try {
    return SampleGauges(RadialGauges(engine.positions(), engine.radii(), *s, options),
                        sample_spheres(*s));
  } catch (const NoGaugeBalls& e) {
    // A few balls between platens (a single ball, two): the run goes on with its axial
    // measurements; the sample strains need a circumference.
    std::fprintf(stderr,
                 "dem: warning: %s; the run goes on without radial, volumetric and "
                 "distortional strain\n",
                 e.what());
    return std::nullopt;
  }
}

SampleReading SampleGauges::read(const Engine& engine, double axial_strain) const {
  const std::vector<Vec3> x = engine.positions();
  const std::vector<double> r = engine.radii();
  const auto contacts = engine.contacts();
  SampleReading out;
  const std::vector<int> counts = engine.contact_counts(contacts);
  out.radial_strain = gauges_.strain(x, &counts);
  out.gauges = static_cast<int>(gauges_.balls().size());
  out.gauges_in_contact = gauges_.in_contact(counts);
  out.volumetric_strain = volumetric_strain(out.radial_strain, axial_strain);
  out.distortional_strain = distortional_strain(out.radial_strain, axial_strain);
  out.lower = spheres_[0].measure(x, r, contacts);
  out.upper = spheres_[1].measure(x, r, contacts);
  return out;
}

}  // namespace dem
