#include "protocol/pack_stage.hpp"

#include <chrono>
#include <cmath>
#include <numbers>

#include "pack/random_pack.hpp"
#include "protocol/scene_setup.hpp"

namespace dem {

PackReport grow_and_settle(Engine& engine, const Scene& scene) {
  const auto start = std::chrono::steady_clock::now();
  const PackSettings& p = scene.pack;
  const double mu = engine.friction();
  const double alpha = engine.local_damping();
  engine.set_friction(0.0);
  engine.set_local_damping(p.local_damping);
  // Walls and box stay fixed while packing; the main stage sets their motion.
  engine.set_strain_rate({0.0, 0.0, 0.0});

  PackReport report;
  report.balls = engine.ball_count();
  // Packing always derives dt from the estimate: a fixed main-stage step need not suit it.
  TimestepSettings ts = scene.timestep;
  ts.fixed = 0;
  // Grow in equal ratios; re-estimate dt as the masses grow (conservative: contacts appear
  // faster than a periodic estimate would see).
  std::vector<double> final_radii = engine.radii();
  for (double& r : final_radii) r /= p.initial_radius_fraction;
  const std::int64_t grow = std::max<std::int64_t>(p.grow_steps, 1);
  const double ratio = std::pow(1.0 / p.initial_radius_fraction, 1.0 / grow);
  constexpr std::int64_t kChunk = 50;
  for (std::int64_t s = 0; s < grow; s += kChunk) {
    report.timestep = choose_timestep(engine, ts, true);
    const std::int64_t n = std::min(kChunk, grow - s);
    for (std::int64_t k = 0; k < n; ++k) {
      engine.scale_radii(ratio);
      engine.cycle(1);
    }
  }
  report.grow_steps = grow;
  // Radii end exactly at their final size, whatever the rounding of the repeated ratio.
  engine.set_radii(final_radii);
  report.timestep = choose_timestep(engine, ts, false);
  for (std::int64_t s = 0; s < p.settle_steps; s += 500) {
    engine.cycle(std::min<std::int64_t>(500, p.settle_steps - s));
    report.timestep = choose_timestep(engine, ts, false);
  }
  report.settle_steps = p.settle_steps;
  // Measured before tiling: the copies are images, so coordination and forces are the same.
  const Measurements m = engine.measure();
  // Copies of a settled periodic box are exact periodic images: tile after settling.
  const auto& tile = scene.pack.tile;
  if (tile[0] * tile[1] * tile[2] > 1) {
    engine.replicate(tile[0], tile[1], tile[2]);
    report.timestep = choose_timestep(engine, ts, false);
  }
  engine.set_friction(mu);
  engine.set_local_damping(alpha);

  double ball_volume = 0;
  for (double r : engine.radii()) ball_volume += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const PackRegion region = pack_request(scene).region;
  const double tiles =
      static_cast<double>(scene.pack.tile[0]) * scene.pack.tile[1] * scene.pack.tile[2];
  report.solid_fraction = ball_volume / (region.volume() * tiles);
  report.coordination = m.coordination;
  report.unbalanced_ratio = m.unbalanced_ratio;
  report.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace dem
