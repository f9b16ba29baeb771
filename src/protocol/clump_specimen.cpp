#include "protocol/clump_specimen.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "clump/clump_template.hpp"
#include "protocol/scene_setup.hpp"
#include "protocol/servo.hpp"
#include "protocol/timestep_choice.hpp"

namespace dem {

namespace {

// Uniform in [0, 1) from the top 53 bits: the same draws on every platform.
double unit_draw(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Uniformly distributed direction on the unit sphere (Archimedes: z uniform in [-1, 1]).
Vec3 random_direction(std::mt19937_64& rng) {
  const double z = 2 * unit_draw(rng) - 1, phi = 2 * std::numbers::pi * unit_draw(rng);
  const double s = std::sqrt(std::max(0.0, 1 - z * z));
  return {s * std::cos(phi), s * std::sin(phi), z};
}

int wall_index(const Engine& e, const std::string& name) {
  const auto& w = e.walls();
  for (std::size_t k = 0; k < w.size(); ++k)
    if (w[k].name == name) return static_cast<int>(k);
  throw std::invalid_argument("clumps: no wall named '" + name + "'");
}

// The platen facing the top wall (normal along +z) and the lateral cylinder.
struct Frame {
  int top = -1, bottom = -1, lateral = -1;
};
Frame frame_of(const Engine& e, const std::string& top) {
  Frame f;
  f.top = wall_index(e, top);
  const auto& w = e.walls();
  for (std::size_t k = 0; k < w.size(); ++k) {
    if (!w[k].active || static_cast<int>(k) == f.top) continue;
    if (w[k].type == kCylinder) f.lateral = static_cast<int>(k);
    if (w[k].type == kPlaten && w[k].normal[2] > 0.99) f.bottom = static_cast<int>(k);
  }
  if (f.bottom < 0 || f.lateral < 0 || !(e.walls()[f.top].normal[2] < -0.99))
    throw std::invalid_argument(
        "clumps: C1 needs a top platen facing -z (clumps.top_wall), a bottom platen facing +z "
        "and an active cylinder wall");
  return f;
}

// Engine with the clumps of `balls` (members 2k, 2k+1 form clump k) and the given walls.
std::unique_ptr<Engine> clump_engine(const Scene& scene, const EngineSetup& setup,
                                     const BallInput& balls, std::vector<WallState> walls) {
  auto e = setup.engine(balls, std::move(walls));
  std::vector<std::vector<int>> groups(balls.x.size() / 2);
  for (std::size_t k = 0; k < groups.size(); ++k)
    groups[k] = {static_cast<int>(2 * k), static_cast<int>(2 * k + 1)};
  e->make_clumps(groups);
  e->set_friction(0.0);  // frictionless like SPEC 7 step 4, so the pack compacts evenly
  e->set_local_damping(scene.pack.local_damping);
  return e;
}

// Servo the top platen to `stress` until the servo error is below 1 % and the pack is at
// rest (prepare.equilibrium_ratio), at most clumps.max_stage_steps steps.
bool servo_stage(Engine& e, const Scene& scene, double stress, std::int64_t& steps) {
  const ClumpSettings& c = scene.clumps;
  double max_speed = 0.5;
  for (const WallSettings& w : scene.walls)
    if (w.name == c.top_wall) max_speed = w.servo_max_speed;
  WallServo servo(e, {{c.top_wall, stress, 0.5, max_speed}});
  TimestepSettings ts = scene.timestep;
  ts.fixed = 0;
  choose_timestep(e, ts, false);
  const std::int64_t every = scene.prepare.check_every;
  bool reached = false;
  for (std::int64_t s = 0; s < c.max_stage_steps && !reached; s += every) {
    for (std::int64_t k = 0; k < every; ++k) {
      servo.update(e, 1);
      e.cycle(1);
    }
    steps += every;
    reached = servo.relative_error() < 0.01 &&
              e.measure().unbalanced_ratio <= scene.prepare.equilibrium_ratio;
  }
  for (WallState& w : e.walls()) w.velocity = {0, 0, 0}, w.radial_velocity = 0;
  return reached;
}

double height_of(const Engine& e, const Frame& f) {
  return e.walls()[f.top].point[2] - e.walls()[f.bottom].point[2];
}

}  // namespace

std::unique_ptr<Engine> make_clump_specimen(Engine& spheres, const Scene& scene,
                                            const EngineSetup& setup, ClumpSpecimenReport& report,
                                            const PrepareLog& log) {
  const auto start = std::chrono::steady_clock::now();
  const ClumpSettings& c = scene.clumps;
  auto say = [&](const std::string& line) {
    if (log) log(line);
  };
  // 1. Every sphere becomes a two-ball clump of (volume_factor times) its volume, centred on
  //    the sphere's centre along a random axis.
  const std::vector<Vec3> xs = spheres.positions();
  const std::vector<double> rs = spheres.radii();
  std::mt19937_64 rng(c.seed);
  BallInput balls;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const ClumpTemplate t = two_ball_clump(rs[i] * std::cbrt(c.volume_factor), c.size_ratio);
    const Vec3 axis = random_direction(rng);
    for (const ClumpMember& m : t.members) {
      const double along = m.offset[2];  // the template's members lie on its z axis
      balls.x.push_back(
          {xs[i][0] + along * axis[0], xs[i][1] + along * axis[1], xs[i][2] + along * axis[2]});
      balls.r.push_back(m.radius);
    }
  }
  std::unique_ptr<Engine> e = clump_engine(scene, setup, balls, spheres.walls());
  const Frame frame = frame_of(*e, c.top_wall);
  // 2. Settle with every wall fixed.
  PrepareSettings settle = scene.prepare;
  settle.max_settle_steps = c.max_stage_steps;
  TimestepSettings ts = scene.timestep;
  ts.fixed = 0;
  choose_timestep(*e, ts, false);
  const EquilibriumReport settled = settle_to_equilibrium(*e, settle);
  report.steps += settled.steps;
  say(fmt::format("  clumps: {} two-ball clumps settled, {} steps, top platen {:.4g} Pa",
                  e->clump_count(), settled.steps, e->wall_loads()[frame.top].stress));
  // 3. Axial compaction with the lateral wall fixed, then the release in geometric stages.
  const double h0 = height_of(*e, frame);
  if (!servo_stage(*e, scene, c.compaction_stress, report.steps)) ++report.unconverged_stages;
  report.compaction_strain = (h0 - height_of(*e, frame)) / h0;
  say(fmt::format("  clumps: compacted at {:.4g} Pa, axial strain {:.4g}, {} steps",
                  c.compaction_stress, report.compaction_strain, report.steps));
  for (int k = 1; k <= c.release_stages; ++k) {
    const double stress = c.compaction_stress * std::pow(c.release_stress / c.compaction_stress,
                                                         static_cast<double>(k) / c.release_stages);
    if (!servo_stage(*e, scene, stress, report.steps)) ++report.unconverged_stages;
    say(fmt::format("  clumps: released to {:.4g} Pa, height {:.5g} m, {} steps", stress,
                    height_of(*e, frame), report.steps));
  }
  // 4. Trim: clumps reaching above H = height_to_diameter x D go; the platen is set at H.
  report.diameter = 2 * e->walls()[frame.lateral].radius;
  const double target = c.height_to_diameter * report.diameter;
  if (target > 0 && height_of(*e, frame) > target) {
    const double top = e->walls()[frame.bottom].point[2] + target;
    const std::vector<Vec3> x = e->positions();
    const std::vector<double> r = e->radii();
    BallInput kept;
    for (std::size_t k = 0; 2 * k + 1 < x.size(); ++k) {
      if (std::max(x[2 * k][2] + r[2 * k], x[2 * k + 1][2] + r[2 * k + 1]) > top) {
        ++report.trimmed;
        continue;
      }
      for (std::size_t m = 2 * k; m <= 2 * k + 1; ++m)
        kept.x.push_back(x[m]), kept.r.push_back(r[m]);
    }
    std::vector<WallState> walls = e->walls();
    walls[frame.top].point[2] = top;
    e = clump_engine(scene, setup, kept, walls);
    if (!servo_stage(*e, scene, c.release_stress, report.steps)) ++report.unconverged_stages;
    say(fmt::format("  clumps: {} clumps above H:D = {:.3g} trimmed, height {:.5g} m",
                    report.trimmed, c.height_to_diameter, height_of(*e, frame)));
  } else if (target > 0) {
    say(
        fmt::format("WARNING: the clump specimen is {:.4g} m high, not above the trim target "
                    "{:.4g} m (clumps.height_to_diameter = {:.3g}); pack a taller sphere "
                    "specimen (pack.height)",
                    height_of(*e, frame), target, c.height_to_diameter));
  }
  // 5. Report: specimen geometry, solid fraction of the clump unions, coordination numbers.
  Engine& out = *e;
  report.clumps = out.clump_count();
  report.balls = out.ball_count();
  report.height = height_of(out, frame);
  report.top_stress = out.wall_loads()[frame.top].stress;
  double volume = 0;
  const std::vector<double> r = out.radii();
  const std::vector<Vec3> x = out.positions();  // one host copy, not two per clump
  for (int k = 0; k < report.clumps; ++k) {
    ClumpTemplate t;
    t.members = {{r[2 * k], {0, 0, 0}}, {r[2 * k + 1], {0, 0, 0}}};
    const Vec3& a = x[2 * k];
    const Vec3& b = x[2 * k + 1];
    const double d = std::hypot(b[0] - a[0], b[1] - a[1], b[2] - a[2]);
    t.members[1].offset = {0, 0, d};
    volume += union_moments(t).volume;
  }
  const double R = 0.5 * report.diameter;
  report.solid_fraction = volume / (std::numbers::pi * R * R * report.height);
  int touching = 0, clump_pairs = 0;
  std::vector<std::pair<int, int>> seen;
  for (const ContactRecord& k : out.contacts()) {
    if (!(k.overlap > 0)) continue;
    ++touching;
    seen.emplace_back(std::min(k.i, k.j) / 2, std::max(k.i, k.j) / 2);
  }
  std::sort(seen.begin(), seen.end());
  clump_pairs = static_cast<int>(std::unique(seen.begin(), seen.end()) - seen.begin());
  report.ball_coordination = report.balls ? 2.0 * touching / report.balls : 0.0;
  report.clump_coordination = report.clumps ? 2.0 * clump_pairs / report.clumps : 0.0;
  out.set_friction(spheres.friction());
  out.set_local_damping(spheres.local_damping());
  report.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return e;
}

}  // namespace dem
