#include "protocol/scene_setup.hpp"

#include <cmath>
#include <stdexcept>

namespace dem {

double series_stiffness(double ka, double kb) {
  if (ka <= 0 || kb <= 0) return 0.0;
  return ka * kb / (ka + kb);
}

LinearLaw ball_contact_law(const Scene& scene) {
  const MaterialSettings& m = scene.material;
  const bool series = scene.contact.stiffness == "series";
  LinearLaw law;
  law.kn = series ? series_stiffness(m.kn, m.kn) : m.kn;
  law.ks = series ? series_stiffness(m.ks, m.ks) : m.ks;
  law.mu = m.friction;
  law.zeta_n = scene.contact.normal_damping;
  law.zeta_s = scene.contact.shear_damping;
  return law;
}

std::vector<WallState> scene_walls(const Scene& scene) {
  const bool series = scene.contact.stiffness == "series";
  std::vector<WallState> walls;
  for (const WallSettings& s : scene.walls) {
    WallState w;
    w.name = s.name;
    w.type = s.type == "cylinder" ? kCylinder : kPlaten;
    w.point = s.point;
    w.normal = s.normal;
    w.radius = s.radius;
    w.height = s.height;
    w.law.kn = series ? series_stiffness(scene.material.kn, s.kn) : s.kn;
    w.law.ks = series ? series_stiffness(scene.material.ks, s.ks) : s.ks;
    w.law.mu = s.friction;
    walls.push_back(w);
  }
  return walls;
}

EngineSettings engine_settings(const Scene& scene, Backend backend) {
  EngineSettings e;
  e.backend = backend;
  e.density = scene.material.density * scene.material.density_scale;
  e.ball_law = ball_contact_law(scene);
  e.skin = scene.neighbour.skin * 2.0 * scene.material.radius;
  e.periodic = scene.domain.periodic;
  e.box_lo = scene.domain.lo;
  e.box_hi = scene.domain.hi;
  e.strain_rate = scene.domain.strain_rate;
  e.gravity = scene.motion.gravity;
  e.local_damping = scene.motion.local_damping;
  return e;
}

PackRequest pack_request(const Scene& scene) {
  PackRequest req;
  const PackSettings& p = scene.pack;
  req.region.cylinder = p.region == "cylinder";
  req.region.radius = 0.5 * p.diameter;
  req.region.height = p.height;
  req.region.lo = scene.domain.lo;
  req.region.hi = scene.domain.hi;
  req.radius = scene.material.radius;
  req.radius_spread = scene.material.radius_spread;
  req.fraction = p.initial_radius_fraction;
  req.seed = scene.run.seed;
  req.count =
      p.count > 0 ? p.count : ball_count_for_porosity(req.region.volume(), p.porosity, req.radius);
  if (req.count <= 0)
    throw std::invalid_argument("pack: the region holds no ball at porosity " +
                                std::to_string(p.porosity));
  return req;
}

}  // namespace dem
