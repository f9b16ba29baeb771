#include "protocol/scene_setup.hpp"
#include "protocol/hertz_restitution.hpp"

#include <cmath>
#include <stdexcept>

namespace dem {

double series_stiffness(double ka, double kb) {
  if (ka <= 0 || kb <= 0) return 0.0;
  return ka * kb / (ka + kb);
}

namespace {

BurgersParams burgers_params(const BurgersSet& b) {
  return {static_cast<Real>(b.km), static_cast<Real>(b.cm), static_cast<Real>(b.kk),
          static_cast<Real>(b.ck)};
}

BondParams bond_params(const Scene& scene) {
  const BondSettings& b = scene.bonds;
  const double r2 = scene.material.radius * scene.material.radius;
  BondParams p;
  p.strength.normal_mean = static_cast<Real>(
      b.grain_normal_strength > 0 ? 4.0 * b.grain_normal_strength * r2 : b.normal_strength);
  p.strength.shear_mean = static_cast<Real>(
      b.grain_shear_strength > 0 ? 4.0 * b.grain_shear_strength * r2 : b.shear_strength);
  p.strength.normal_sd = static_cast<Real>(b.normal_strength_sd);
  p.strength.shear_sd = static_cast<Real>(b.shear_strength_sd);
  p.strength.seed = b.seed;
  p.bond_new_contacts = b.bond_new_contacts ? 1 : 0;
  p.removed_friction = static_cast<Real>(b.removed_friction.value_or(scene.material.friction));
  return p;
}

template <bool Elastic, bool Film, bool Bonds>
BallLaw burgers_law(const Scene& scene) {
  const BurgersSettings& b = scene.contact.burgers;
  BurgersLaw<Elastic, Film, Bonds> law;
  if constexpr (Elastic)
    law.normal.ec = static_cast<Real>(b.compression_stiffness);
  else
    law.normal.compression = burgers_params(b.compression);
  law.normal.tension = burgers_params(b.tension);
  if constexpr (Film) {
    const FilmSettings& f = scene.contact.film;
    law.normal.film.half_thickness = static_cast<Real>(f.half_thickness);
    law.normal.film.aspect_ratio = static_cast<Real>(f.aspect_ratio);
    law.normal.film.a0 = static_cast<Real>(f.a0);
    law.normal.film.creep_exponent = static_cast<Real>(f.creep_exponent);
  }
  law.shear.params = burgers_params(b.shear);
  if (scene.bonds.unbonded_shear == "frictional")
    law.shear.frictional_ks = ball_contact_law(scene).ks;  // material.ks, series or contact
  law.mu = static_cast<Real>(scene.material.friction);
  if constexpr (Bonds) law.bonds = bond_params(scene);
  return law;
}

template <bool Elastic>
BallLaw burgers_law_of(const Scene& scene) {
  if (scene.contact.film.enabled) return burgers_law<Elastic, true, true>(scene);
  if (scene.bonds.enabled) return burgers_law<Elastic, false, true>(scene);
  return burgers_law<Elastic, false, false>(scene);
}

// Effective moduli of two elastic bodies (Johnson 1985): 1/E* = sum (1 - nu^2)/E,
// 1/G* = sum 2 (2 - nu)(1 + nu)/E (docs/contact-hertz-mindlin.md).
struct Elastic {
  double e, nu;
};
double effective_young(Elastic a, Elastic b) {
  return 1.0 / ((1 - a.nu * a.nu) / a.e + (1 - b.nu * b.nu) / b.e);
}
double effective_shear(Elastic a, Elastic b) {
  return 1.0 / (2 * (2 - a.nu) * (1 + a.nu) / a.e + 2 * (2 - b.nu) * (1 + b.nu) / b.e);
}

HertzMindlinLaw hertz_law(const Scene& scene, Elastic other) {
  const MaterialSettings& m = scene.material;
  const Elastic ball{m.youngs_modulus, m.poisson_ratio};
  HertzMindlinLaw law;
  law.e_star = static_cast<Real>(effective_young(ball, other));
  law.g_star = static_cast<Real>(effective_shear(ball, other));
  law.beta = static_cast<Real>(restitution_beta(m.restitution));
  law.shear_modulus = static_cast<Real>(m.youngs_modulus / (2 * (1 + m.poisson_ratio)));
  law.poisson = static_cast<Real>(m.poisson_ratio);
  return law;
}

}  // namespace

BallLaw scene_ball_law(const Scene& scene) {
  if (scene.contact.model == "hertz-mindlin") {
    const MaterialSettings& m = scene.material;
    HertzMindlinLaw law = hertz_law(scene, {m.youngs_modulus, m.poisson_ratio});
    law.mu = static_cast<Real>(m.friction);
    return law;
  }
  if (scene.contact.model == "burgers") return burgers_law_of<false>(scene);
  if (scene.contact.model == "burgers-modified") return burgers_law_of<true>(scene);
  const LinearLaw linear = ball_contact_law(scene);
  if (!scene.bonds.enabled) return linear;
  const MaterialSettings& m = scene.material;
  const bool series = scene.contact.stiffness == "series";
  const double kt = m.kt.value_or(m.kn);
  BondedLinearLaw law;
  law.normal.kc = linear.kn;
  law.normal.kt = static_cast<Real>(series ? series_stiffness(kt, kt) : kt);
  law.shear.ks = linear.ks;
  law.mu = linear.mu;
  law.bonds = bond_params(scene);
  return law;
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
    // The walls take the ball-ball dashpots (contact.normal_damping, contact.shear_damping,
    // fractions of critical with m_eff = the ball's mass): a damped ball bounces off a platen
    // as off a ball (issue 33.4).
    w.law.zeta_n = scene.contact.normal_damping;
    w.law.zeta_s = scene.contact.shear_damping;
    if (scene.contact.model == "hertz-mindlin") {  // walls take the balls' E, nu when unset
      const MaterialSettings& m = scene.material;
      w.law.kn = w.law.ks = 0;
      w.law.hertz = hertz_law(scene, {s.youngs_modulus.value_or(m.youngs_modulus),
                                      s.poisson_ratio.value_or(m.poisson_ratio)});
      w.law.hertz.mu = static_cast<Real>(s.friction);
    }
    walls.push_back(w);
  }
  return walls;
}

EngineSettings engine_settings(const Scene& scene, Backend backend) {
  EngineSettings e;
  e.backend = backend;
  e.density = scene.material.density * scene.material.density_scale;
  e.ball_law = ball_contact_law(scene);
  // neighbour.skin is a fraction of the mean ball diameter: of the placed balls if any.
  double mean_radius = scene.material.radius;
  if (!scene.balls.empty()) {
    double sum = 0;
    for (const BallSettings& b : scene.balls) sum += b.radius;
    mean_radius = sum / static_cast<double>(scene.balls.size());
  }
  e.skin = scene.neighbour.skin * 2.0 * mean_radius;
  e.periodic = scene.domain.periodic;
  e.box_lo = scene.domain.lo;
  e.box_hi = scene.domain.hi;
  e.strain_rate = scene.domain.strain_rate;
  e.gravity = scene.motion.gravity;
  e.local_damping = scene.motion.local_damping;
  return e;
}

BallInput placed_balls(const Scene& scene) {
  BallInput in;
  for (const BallSettings& b : scene.balls) {
    in.x.push_back(b.position);
    in.r.push_back(b.radius);
    in.v.push_back(b.velocity);
    in.w.push_back(b.spin);
    in.fixed.push_back(b.fixed ? 1 : 0);
  }
  return in;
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

EngineSetup engine_setup(const Scene& scene, Backend backend) {
  return {engine_settings(scene, backend), scene_walls(scene), scene_ball_law(scene)};
}

}  // namespace dem
