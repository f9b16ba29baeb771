#include "protocol/prepare_stage.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "measure/engine_sample.hpp"
#include "protocol/cage_fit.hpp"
#include "protocol/servo.hpp"

namespace dem {

EquilibriumReport settle_to_equilibrium(Engine& engine, const PrepareSettings& p,
                                        const std::function<bool()>& give_up) {
  EquilibriumReport r;
  while (r.steps < p.max_settle_steps) {
    const std::int64_t n = std::min(p.check_every, p.max_settle_steps - r.steps);
    engine.cycle(n);
    r.steps += n;
    r.unbalanced_ratio = engine.measure().unbalanced_ratio;
    if (r.unbalanced_ratio <= p.equilibrium_ratio) {
      r.reached = true;
      break;
    }
    if (give_up && give_up()) break;
  }
  return r;
}

double isotropic_wall_stress(Engine& engine) {
  double load = 0, area = 0;
  const std::vector<WallLoad> loads = engine.wall_loads();
  for (std::size_t w = 0; w < loads.size(); ++w) {
    if (!engine.walls()[w].active) continue;
    load += loads[w].normal;
    area += loads[w].area;
  }
  return area > 0 ? load / area : 0.0;
}

namespace {

// Mean overlap / mean diameter of the touching ball-ball contacts.
double mean_relative_overlap(const Engine& engine) {
  const auto contacts = engine.contacts();
  const auto radii = engine.radii();
  double overlap = 0, diameter = 0;
  int n = 0;
  for (const auto& c : contacts) {
    if (!(c.overlap > 0)) continue;
    overlap += c.overlap;
    diameter += radii[c.i] + radii[c.j];
    ++n;
  }
  return n > 0 && diameter > 0 ? overlap / diameter : 0.0;
}

}  // namespace

ReductionReport reduce_to_target_stress(Engine& engine, const PrepareSettings& p,
                                        const PrepareLog& log) {
  ReductionReport r;
  r.stress_before = r.stress_after = isotropic_wall_stress(engine);
  double share = 0.5;
  while (r.stress_after > p.target_stress) {
    if (r.rounds >= p.max_reductions)
      throw std::runtime_error(fmt::format(
          "preparation: the isotropic stress is still {:.4g} Pa after {} radius reductions "
          "(target prepare.target_stress = {:.4g} Pa); raise prepare.max_reductions or "
          "prepare.max_settle_steps",
          r.stress_after, r.rounds, p.target_stress));
    // The stress is carried by the overlaps: remove half the mean overlap (relative to the
    // diameter) per round, so that the reduction converges geometrically. Close to the
    // target contacts open as the overlaps shrink and a round can make the pack fall loose
    // (stress far below the target, every ball a rattler, which step 6 then repairs only
    // slowly): such a round is undone and retried with half the share, down to 1/32.
    const std::vector<Vec3> x = engine.positions(), v = engine.velocities();
    const std::vector<Vec3> w = engine.angular_velocities();
    const std::vector<double> radii = engine.radii();
    const double shrink = 1.0 - share * std::max(mean_relative_overlap(engine), 1e-7);
    engine.scale_radii(shrink);
    // A pack that falls loose shows it early: its wall stress drops below the quarter.
    const EquilibriumReport eq = settle_to_equilibrium(
        engine, p, [&] { return isotropic_wall_stress(engine) < 0.25 * p.target_stress; });
    r.steps += eq.steps;
    const double stress = isotropic_wall_stress(engine);
    ++r.rounds;
    const bool undo = stress < 0.25 * p.target_stress && share > 0.5 / 32;
    if (log)
      log(fmt::format("  reduction {}: radii x {:.7f}, stress {:.4g} Pa, {} steps{}", r.rounds,
                      shrink, stress, eq.steps,
                      undo ? " (below a quarter of the target: undone, retried with half)" : ""));
    if (undo) {
      engine.set_radii(radii);
      engine.set_positions(x);
      engine.set_velocities(v);
      engine.set_angular_velocities(w);
      share *= 0.5;
      continue;
    }
    r.radius_factor *= shrink;
    r.stress_after = stress;
  }
  return r;
}

namespace {

// The obstacles of ball b's cage: the balls and active walls whose surface is within 3 r_b
// of b's surface.
std::vector<CageObstacle> cage_of(std::size_t b, const std::vector<Vec3>& x,
                                  const std::vector<double>& r,
                                  const std::vector<WallState>& walls) {
  std::vector<CageObstacle> cage;
  const double reach = 3 * r[b];
  for (std::size_t j = 0; j < x.size(); ++j) {
    if (j == b) continue;
    const CageObstacle o{CageObstacle::kBall, x[j], {0, 0, 1}, r[j]};
    if (cage_clearance(o, x[b]) - r[b] < reach) cage.push_back(o);
  }
  for (const WallState& w : walls) {
    if (!w.active) continue;
    const CageObstacle o{w.type == kPlaten ? CageObstacle::kPlaten : CageObstacle::kCylinder,
                         w.point, w.normal, w.radius};
    if (cage_clearance(o, x[b]) - r[b] < reach) cage.push_back(o);
  }
  return cage;
}

}  // namespace

EnlargeReport enlarge_loose_balls(Engine& engine, const PrepareSettings& p, const PrepareLog& log) {
  EnlargeReport r;
  bool first = true;
  // Rounds each ball has been short of contacts in a row: a ball whose new contacts keep
  // opening in the re-equilibration (a corner, a cage that moves with it) has its sliver
  // doubled every round from the fifth on, a gentle escalation instead of the study's blind
  // 1 % enlargement, which with stiff contacts throws the stress far above the target.
  std::vector<int> short_rounds;
  constexpr int kPlainRounds = 4;
  while (true) {
    const std::vector<int> counts = engine.contact_counts();
    short_rounds.resize(counts.size(), 0);
    std::vector<Vec3> centres = engine.positions();
    std::vector<double> radii = engine.radii();
    const std::vector<Vec3> x = centres;
    const std::vector<double> before = radii;
    int loose = 0;
    // Overlap of a new contact: half the one whose force alone, over a (2R)^2 face,
    // would reach the target stress (and at least 1e-9 R, so that it counts as touching).
    const BallLaw law = engine.ball_law();
    const double kn = std::holds_alternative<LinearLaw>(law) ? std::get<LinearLaw>(law).kn : 0.0;
    for (std::size_t b = 0; b < counts.size(); ++b) {
      if (counts[b] >= p.min_contacts) {
        short_rounds[b] = 0;
        continue;
      }
      ++loose;
      const double face = 4 * before[b] * before[b];
      const double sliver =
          std::max(kn > 0 ? 0.5 * p.target_stress * face / kn : 0.0, 1e-9 * before[b]) *
          std::ldexp(1.0, std::max(0, ++short_rounds[b] - kPlainRounds));
      // A ball short of contacts is a rattler: grow it to the largest ball its cage holds
      // (seen with the balls already refitted this round), at that place, plus the sliver;
      // at least its own radius plus the sliver, at most enlarge_factor times it per round.
      const CageFit fit =
          fit_in_cage(cage_of(b, centres, radii, engine.walls()), x[b], before[b], 2 * before[b]);
      centres[b] = fit.centre;
      radii[b] = std::min(std::max(fit.radius, before[b]) + sliver, before[b] * p.enlarge_factor);
    }
    if (first) r.initial_fraction = counts.empty() ? 0.0 : double(loose) / counts.size();
    first = false;
    r.left_short = loose;
    if (loose == 0) break;
    if (r.rounds >= p.max_enlarge_rounds && loose <= p.max_loose_fraction * counts.size()) break;
    if (r.rounds >= p.max_enlarge_rounds)
      throw std::runtime_error(fmt::format(
          "preparation: {} balls still have fewer than prepare.min_contacts = {} contacts "
          "after {} enlargement rounds (more than prepare.max_loose_fraction = {:.4g} of "
          "{}); raise prepare.max_enlarge_rounds or lower prepare.equilibrium_ratio (a pack "
          "that is not quite at rest reopens new contacts)",
          loose, p.min_contacts, r.rounds, p.max_loose_fraction, counts.size()));
    engine.set_positions(centres);
    engine.set_radii(radii);
    r.enlarged += loose;
    const EquilibriumReport eq = settle_to_equilibrium(engine, p);
    r.steps += eq.steps;
    ++r.rounds;
    if (log)
      log(fmt::format("  enlargement {}: {} balls had < {} contacts, stress {:.4g} Pa, {} steps",
                      r.rounds, loose, p.min_contacts, isotropic_wall_stress(engine), eq.steps));
  }
  return r;
}

PrepareReport prepare_specimen(Engine& engine, const Scene& scene, const PrepareLog& log) {
  const auto start = std::chrono::steady_clock::now();
  const PrepareSettings& p = scene.prepare;
  PrepareReport report;
  const double mu = engine.friction();
  const double alpha = engine.local_damping();
  engine.set_friction(0.0);  // SPEC 7 step 4: frictionless so the pack becomes isotropic
  engine.set_local_damping(scene.pack.local_damping);
  settle_to_equilibrium(engine, p);
  report.reduction = reduce_to_target_stress(engine, p, log);
  report.enlarge = enlarge_loose_balls(engine, p, log);
  // The enlargements raise the stress again: alternate one uniform reduction round with
  // the minimal enlargements until both criteria hold together.
  report.isotropic_stress = isotropic_wall_stress(engine);
  for (int cycle = 0; report.isotropic_stress > p.target_stress && cycle < p.max_reductions;
       ++cycle) {
    const double shrink = 1.0 - 0.5 * std::max(mean_relative_overlap(engine), 1e-7);
    engine.scale_radii(shrink);
    report.reduction.radius_factor *= shrink;
    report.reduction.steps += settle_to_equilibrium(engine, p).steps;
    ++report.reduction.rounds;
    if (log)
      log(fmt::format("  alternation {}: radii x {:.7f}, stress {:.4g} Pa", cycle + 1, shrink,
                      isotropic_wall_stress(engine)));
    const EnlargeReport again = enlarge_loose_balls(engine, p, log);
    report.enlarge.rounds += again.rounds;
    report.enlarge.enlarged += again.enlarged;
    report.enlarge.steps += again.steps;
    report.isotropic_stress = isotropic_wall_stress(engine);
    ++report.alternations;
  }
  report.coordination = engine.measure().coordination;
  if (const auto sample = cylinder_sample(engine)) {
    const SphereAverages a = sphere_averages(engine, *sample);
    report.solid_fraction = a.solid_fraction;
    report.sphere_coordination = a.coordination;
  }
  const std::vector<int> counts = engine.contact_counts();
  report.min_contacts_found = counts.empty() ? 0 : *std::min_element(counts.begin(), counts.end());
  report.balls_below_min_contacts = static_cast<int>(
      std::count_if(counts.begin(), counts.end(), [&](int c) { return c < p.min_contacts; }));
  engine.set_friction(mu);
  engine.set_local_damping(alpha);
  report.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

EquilibriumReport finish_specimen(Engine& engine, const Scene& scene) {
  const PrepareSettings& p = scene.prepare;
  const double alpha = engine.local_damping();
  engine.set_local_damping(scene.pack.local_damping);
  EquilibriumReport r;
  if (p.finish == "remove-lateral") {
    engine.remove_wall(p.lateral_wall);
    r = settle_to_equilibrium(engine, p);
  } else if (p.finish == "isotropic-servo") {
    std::vector<ServoTarget> targets;
    for (const WallState& w : engine.walls())
      if (w.active) targets.push_back({w.name, p.confining_stress, 0.5, 0.5});
    WallServo servo(engine, targets);
    while (r.steps < p.max_settle_steps) {
      for (std::int64_t k = 0; k < p.check_every; ++k) {
        servo.update(engine, 1);
        engine.cycle(1);
      }
      r.steps += p.check_every;
      r.unbalanced_ratio = engine.measure().unbalanced_ratio;
      if (r.unbalanced_ratio <= p.equilibrium_ratio && servo.relative_error() < 0.01) {
        r.reached = true;
        break;
      }
    }
    for (WallState& w : engine.walls()) w.velocity = {0, 0, 0}, w.radial_velocity = 0;
  }
  engine.set_local_damping(alpha);
  return r;
}

}  // namespace dem
