#include "protocol/compress.hpp"

#include <fmt/format.h>

#include <cmath>

#include "protocol/energy_guard.hpp"

namespace dem {

AxialStrainGauge::AxialStrainGauge(const Engine& engine) { length0_ = length(engine); }

namespace {
bool has_platens(const Engine& engine) {
  return engine.wall_index("top") >= 0 && engine.wall_index("bottom") >= 0;
}
}  // namespace

// Signed, so that platens which passed each other give a strain below -1, not a plausible one.
double AxialStrainGauge::length(const Engine& engine) const {
  if (has_platens(engine)) return engine.platen_separation();
  return engine.box_length()[2];
}

double AxialStrainGauge::strain(const Engine& engine) const {
  return length0_ > 0 ? (length(engine) - length0_) / length0_ : 0.0;
}

double confining_stress(const RunSettings& run) {
  return run.deviator_stress * (run.stress_ratio - 1.0 / 3.0);
}

std::vector<ServoTarget> servo_targets(const Scene& scene) {
  std::vector<ServoTarget> targets;
  const bool triaxial = scene.run.deviator_stress > 0;
  const double p = confining_stress(scene.run);
  for (const WallSettings& w : scene.walls) {
    if (triaxial && (w.name == "top" || w.name == "lateral"))
      targets.push_back({w.name, w.name == "top" ? scene.run.deviator_stress + p : p,
                         w.servo_relaxation, w.servo_max_speed});
    else if (w.servo_stress)
      targets.push_back({w.name, *w.servo_stress, w.servo_relaxation, w.servo_max_speed});
  }
  return targets;
}

namespace {

// The load of a servo-controlled creep test is on once every servo wall's stress is this
// close (relative) to its target at a history record.
constexpr double kLoadOnError = 0.05;

// Platens closer than one ball diameter hold no specimen between them any more: a collapsed
// specimen (or one squeezed out past the platen rims) whose strains would be meaningless from
// here on. This stop is always on, whatever the scene's failure settings.
std::string collapse_failure(const Engine& engine, double length0) {
  if (!has_platens(engine) || !(length0 > 0)) return {};
  const double separation = engine.platen_separation();
  const double diameter = 2.0 * engine.max_radius();
  if (separation >= diameter) return {};
  return fmt::format(
      "failure: the platens are {:.4g} m apart ({:.4g} % of the initial height), less than "
      "one ball diameter ({:.4g} m): the specimen collapsed (set run.failure_rate_ratio or "
      "run.max_strain_rate to stop at the onset of runaway creep instead)",
      separation, 100.0 * separation / length0, diameter);
}

}  // namespace

MainStageReport run_main_stage(Engine& engine, const Scene& scene, const Recorder& record,
                               const MainStageState* resume, const StageHook& hook) {
  const RunSettings& run = scene.run;
  engine.set_strain_rate(scene.domain.strain_rate);
  WallServo servo(engine, servo_targets(scene));
  MainStageReport report;
  MainStageState& st = report.state;
  KineticEnergyGuard energy_guard(run.max_kinetic_growth);
  StabilityGuard guard(run);
  BoundaryWork work;
  // The energy balance needs every external source: not with gravity or a deforming box.
  const Vec3d& g = scene.motion.gravity;
  const Vec3d& rate = scene.domain.strain_rate;
  const bool balance =
      g[0] == 0 && g[1] == 0 && g[2] == 0 && rate[0] == 0 && rate[1] == 0 && rate[2] == 0;
  if (resume) {
    // Wall velocities, removed walls and the timestep are the engine's (restored).
    st = *resume;
    energy_guard.restore(st.guard_records, st.guard_recent);
    work.restore(st.work);
    servo.restore_error(st.servo_error);
  } else {
    for (std::size_t w = 0; w < scene.walls.size(); ++w) {
      engine.walls()[w].velocity = scene.walls[w].velocity;
      engine.walls()[w].radial_velocity = scene.walls[w].radial_velocity;
    }
    st.length0 = AxialStrainGauge(engine).length0();
    st.timestep = choose_timestep(engine, scene.timestep, false);
    st.start_step = engine.step_count();
    st.start_time = engine.time();
  }
  guard.check_start(engine, scene);
  const AxialStrainGauge gauge(st.length0);
  const std::int64_t max_steps = run.steps > 0 ? run.steps : INT64_MAX;

  // Failure (runaway creep): the axial strain rate between records, against an absolute
  // limit and against a multiple of the slowest rate seen so far (the secondary creep rate).
  auto measure_and_record = [&] {
    const Measurements m = engine.measure();
    guard.check_record(engine, m);
    const double strain = gauge.strain(engine);
    record(engine, m, strain);
    if (st.recorded_at < 0) st.energy_start = m.kinetic_energy + m.stored_energy;
    st.recorded_at = st.done;
    work.add(engine, m);
    st.work = work.state();
    const std::optional<double> supplied =
        balance ? std::optional<double>(st.energy_start + work.state().absolute) : std::nullopt;
    if (const auto blown = energy_guard.check(m.kinetic_energy, m.stored_energy, supplied))
      guard.trip(
          "kinetic_energy",
          fmt::format(
              "numerical instability at step {} (t = {:.6g} s): {}; lower timestep.safety (the "
              "timestep is {:.6g} s) or check the contact law's stiffness and viscosities",
              engine.step_count(), engine.time(), *blown, engine.timestep()));
    // The failure stops judge the specimen's creep, so their window opens at the first record
    // with the load on (every servo wall within kLoadOnError of its target): before it the
    // strain rate is the loading ramp's, set by the servo's speed (a specimen that collapses
    // on the ramp meets the platen stop below).
    st.load_on = st.load_on || servo.all_within(engine, kLoadOnError);
    if (st.load_on) {
      st.recent_time.push_back(engine.time());
      st.recent_strain.push_back(strain);
    }
    if (st.recent_time.size() > static_cast<std::size_t>(run.failure_window) + 1) {
      st.recent_time.erase(st.recent_time.begin());
      st.recent_strain.erase(st.recent_strain.begin());
    }
    // The absolute limit judges the rate over the records so far (up to the window), so a
    // specimen that runs away as the load goes on stops at once; the ratio needs the window.
    const bool spanned = st.recent_time.size() == static_cast<std::size_t>(run.failure_window) + 1;
    const double dt = st.recent_time.empty() ? 0.0 : engine.time() - st.recent_time.front();
    if (gauge.available() && dt > 0) {
      const double rate = std::abs(strain - st.recent_strain.front()) / dt;
      if (run.max_strain_rate > 0 && rate > run.max_strain_rate)
        st.failure =
            fmt::format("failure: axial strain rate {:.4g} 1/s > run.max_strain_rate = {:.4g}",
                        rate, run.max_strain_rate);
      if (spanned && run.failure_rate_ratio > 0 && st.slowest > 0 &&
          rate > run.failure_rate_ratio * st.slowest)
        st.failure = fmt::format(
            "failure: axial strain rate {:.4g} 1/s > run.failure_rate_ratio = {} x the slowest "
            "rate {:.4g} 1/s",
            rate, run.failure_rate_ratio, st.slowest);
      if (spanned && rate > 0 && (st.slowest == 0 || rate < st.slowest)) st.slowest = rate;
    }
    if (const std::string collapsed = collapse_failure(engine, st.length0); !collapsed.empty())
      st.failure = collapsed;
    st.guard_records = energy_guard.records();
    st.guard_recent = energy_guard.recent();
  };
  const std::int64_t servo_every = run.servo_every;
  if (!resume) {
    for (const WallSettings& w : scene.walls)
      if (w.remove_at_step == 0) engine.remove_wall(w.name);
    servo.update(engine, servo_every);
    st.servo_error = servo.relative_error();
    measure_and_record();
  }
  // Stop checks every few steps keep strain/time limits sharp without a host sync per step.
  constexpr std::int64_t kCheckEvery = 10;
  std::int64_t& done = st.done;
  while (true) {
    if (hook) hook(engine, st);
    std::string reason;
    if (done >= max_steps) reason = fmt::format("run.steps = {} reached", run.steps);
    if (run.time > 0 && engine.time() - st.start_time >= run.time)
      reason = fmt::format("run.time = {:.6g} s reached", run.time);
    if (run.max_axial_strain > 0 && gauge.available() &&
        std::abs(gauge.strain(engine)) >= run.max_axial_strain)
      reason = fmt::format("|axial strain| >= run.max_axial_strain = {}", run.max_axial_strain);
    if (!st.failure.empty()) reason = st.failure;
    if (!reason.empty()) {
      report.stop_reason = reason;
      break;
    }
    std::int64_t chunk = std::min(kCheckEvery, max_steps - done);
    const std::int64_t to_record = run.history_every - done % run.history_every;
    chunk = std::min(chunk, to_record);
    for (std::size_t w = 0; w < scene.walls.size(); ++w) {
      const std::int64_t at = scene.walls[w].remove_at_step;
      if (at > done) chunk = std::min(chunk, at - done);
    }
    if (!servo.empty()) chunk = std::min(chunk, servo_every - done % servo_every);
    if (scene.timestep.update_every > 0) {
      const std::int64_t to_update =
          scene.timestep.update_every - done % scene.timestep.update_every;
      chunk = std::min(chunk, to_update);
    }
    engine.cycle(chunk);
    done += chunk;
    for (std::size_t w = 0; w < scene.walls.size(); ++w)
      if (scene.walls[w].remove_at_step == done) engine.remove_wall(scene.walls[w].name);
    if (!servo.empty() && done % servo_every == 0) {
      servo.update(engine, servo_every);
      st.servo_error = servo.relative_error();
    }
    if (scene.timestep.update_every > 0 && done % scene.timestep.update_every == 0) {
      st.timestep = choose_timestep(engine, scene.timestep, false);
      guard.check_start(engine, scene);
    }
    if (done % run.history_every == 0) measure_and_record();
  }
  report.resume_state = st;
  if (report.last_record_off_schedule()) measure_and_record();
  report.timestep = st.timestep;
  report.steps = engine.step_count() - st.start_step;
  report.simulated_time = engine.time() - st.start_time;
  report.axial_strain = gauge.strain(engine);
  report.servo_error = servo.relative_error();
  report.guard_warnings = guard.warnings();
  return report;
}

}  // namespace dem
