#include "protocol/stability_guard.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace dem {

namespace {

// Steps and time of the main stage, as the summary counts them (issue 34.11).
std::string at_step(const Engine& e, std::int64_t step0, double time0) {
  return fmt::format("at main-stage step {} (t = {:.6g} s since its start)", e.step_count() - step0,
                     e.time() - time0);
}

// Where a ball is, for messages: its index and position.
std::string ball_site(const Engine& e, int b) {
  const std::vector<Vec3> x = e.positions();
  if (b < 0 || b >= static_cast<int>(x.size())) return fmt::format("ball {}", b);
  return fmt::format("ball {} at ({:.4g}, {:.4g}, {:.4g}) m", b, x[b][0], x[b][1], x[b][2]);
}

// Non-finite state: the measurement that showed it and the first ball whose position or
// velocity is not finite.
void check_finite(const Engine& engine, const Measurements& m, const std::string& when) {
  auto fail = [&](const std::string& what) {
    std::string where;
    const std::vector<Vec3> x = engine.positions(), v = engine.velocities();
    for (std::size_t b = 0; b < x.size() && where.empty(); ++b)
      for (int q = 0; q < 3; ++q)
        if (!std::isfinite(x[b][q]) || !std::isfinite(v[b][q])) {
          where = fmt::format(" (first non-finite ball: {})", b);
          break;
        }
    throw UnstableRun(fmt::format(
        "numerical instability {}: {} is not finite{}; the timestep {:.6g} s is probably too "
        "large for the contact stiffness (lower timestep.safety or timestep.fixed, or raise "
        "material.density_scale)",
        when, what, where, engine.timestep()));
  };
  if (!std::isfinite(m.kinetic_energy)) fail("the kinetic energy");
  if (!std::isfinite(m.stored_energy)) fail("the contact energy");
  if (!std::isfinite(m.mean_unbalanced)) fail("the unbalanced force");
  for (std::size_t w = 0; w < m.walls.size(); ++w)
    if (!std::isfinite(m.walls[w].stress))
      fail("the stress on wall '" + engine.walls()[w].name + "'");
}

}  // namespace

std::vector<BurgersStepRatio> burgers_step_ratios(const Scene& scene, double dt) {
  std::vector<BurgersStepRatio> out;
  const std::string& model = scene.contact.model;
  if (model != "burgers" && model != "burgers-modified") return out;
  auto add = [&](const char* name, const BurgersSet& b) {
    const std::string key = std::string("contact.burgers.") + name;
    if (b.cm > 0) out.push_back({key + " km/cm (Maxwell)", dt * b.km / b.cm});
    if (b.ck > 0) out.push_back({key + " kk/ck (Kelvin)", dt * b.kk / b.ck});
  };
  if (model == "burgers") add("compression", scene.contact.burgers.compression);
  add("tension", scene.contact.burgers.tension);
  add("shear", scene.contact.burgers.shear);
  std::stable_sort(out.begin(), out.end(),
                   [](const auto& a, const auto& b) { return a.ratio > b.ratio; });
  return out;
}

void StabilityGuard::trip(const std::string& name, const std::string& message) {
  if (run_.guard == "stop") throw UnstableRun(message);
  if (!warned_.insert(name).second) return;
  warnings_.push_back(message);
  std::fprintf(stderr, "dem: warning (run.guard = \"warn\"): %s\n", message.c_str());
}

// The central-difference Burgers update (SPEC 5.4) advances a Kelvin element by
// (1 - x/2)/(1 + x/2) per step, x = dt K/C, against exp(-x) exactly: after one retardation
// time the creep is off by about x^2/12 (0.08 % at x = 0.1, 8 % at x = 1), and for x > 2
// the factor turns negative (an oscillation the physics does not have).
void StabilityGuard::check_start(const Engine& engine, const Scene& scene) {
  if (run_.max_burgers_step <= 0) return;
  const std::vector<BurgersStepRatio> r = burgers_step_ratios(scene, engine.timestep());
  if (r.empty() || r.front().ratio <= run_.max_burgers_step) return;
  trip("burgers_step",
       fmt::format("Burgers step beyond the accurate range {}: dt K/C = {:.4g} for {} with dt "
                   "= {:.6g} s, above run.max_burgers_step = {} (error of the creep about "
                   "(dt K/C)^2/12 per retardation time); lower timestep.safety or "
                   "material.density_scale, or check the viscosity",
                   at_step(engine, start_step_, start_time_), r.front().ratio, r.front().element,
                   engine.timestep(), run_.max_burgers_step));
}

void StabilityGuard::check_record(Engine& engine, const Measurements& m, bool energy_created) {
  const std::string when = at_step(engine, start_step_, start_time_);
  check_finite(engine, m, when);
  if (run_.max_overlap > 0) {
    const OverlapSite o = engine.largest_overlap();
    if (o.ratio > run_.max_overlap) {
      const std::string where =
          o.wall >= 0 ? fmt::format("{} and wall '{}'", ball_site(engine, o.ball),
                                    engine.walls()[o.wall].name)
                      : fmt::format("{} and ball {}", ball_site(engine, o.ball), o.other);
      // Energy nothing supplied, most of it kinetic: the balls were not pressed together by a
      // load but thrown into each other, the pack itself exploded (issue 34.11).
      const bool exploded = energy_created && m.kinetic_energy > m.stored_energy;
      bool walls_move = false;
      for (const WallState& w : engine.walls())
        walls_move = walls_move || (w.active && (w.velocity[0] != 0 || w.velocity[1] != 0 ||
                                                 w.velocity[2] != 0 || w.radial_velocity != 0));
      const std::string hint =
          exploded ? fmt::format(
                         "the balls hold more energy than the initial state and the walls "
                         "supplied, {:.4g} J of it kinetic against {:.4g} J stored: the pack "
                         "exploded, a numerical instability (lower timestep.safety, set "
                         "timestep.update_every)",
                         m.kinetic_energy, m.stored_energy)
          : walls_move ? "the contacts are too soft for the load or the walls move too fast "
                         "(raise material.kn / the wall kn, lower timestep.safety or the wall "
                         "velocity)"
                       : "the contacts are too soft for the load (raise material.kn / the wall "
                         "kn, lower the load or timestep.safety)";
      trip("overlap", fmt::format("overlap beyond run.max_overlap = {} {}: {:.4g} of the radius "
                                  "between {}; {}",
                                  run_.max_overlap, when, o.ratio, where, hint));
    }
  }
  // SPEC 4's t_crit = sqrt(m / k) sums the stiffness of each ball's contacts. With the
  // neighbours moving too, Gershgorin bounds the highest frequency by w^2 <= 2 k / m, and
  // central differences are stable for dt <= 2 / w: every dt <= sqrt(2) t_crit is stable.
  // Above that bound the step may be unstable, and the guard trips.
  const CriticalStep c = engine.critical_timestep(false);
  const double bound = std::sqrt(2.0) * c.t_crit;
  if (c.t_crit > 0 && engine.timestep() > bound)
    trip("timestep",
         fmt::format("timestep above the stability bound {}: dt = {:.6g} s > sqrt(2) t_crit = "
                     "{:.6g} s of the current contacts (t_crit = {:.6g} s, limiting {}); set "
                     "timestep.update_every to re-estimate it during the stage, or lower "
                     "timestep.safety",
                     when, engine.timestep(), bound, c.t_crit, ball_site(engine, c.ball)));
}

}  // namespace dem
