#include "protocol/stage_runner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "protocol/energy_guard.hpp"
#include "protocol/protocol_registry.hpp"

namespace dem {

namespace {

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

// The guards run at least this often (steps), between history records too.
constexpr std::int64_t kGuardEvery = 100;

// Guard messages count the main stage's steps, as the summary does (issue 34.11).
std::string stage_step(const Engine& engine, const MainStageState& st) {
  return fmt::format("at main-stage step {} (t = {:.6g} s since its start)",
                     engine.step_count() - st.start_step, engine.time() - st.start_time);
}

// What to change after an energy blow-up: the step, its re-estimate, the contact law, and
// the walls' kn where the scene has walls.
std::string energy_hint(const Engine& engine, const Scene& scene, const MainStageState& st) {
  return fmt::format(
      "lower timestep.safety (the timestep is {:.6g} s, the critical estimate at its choice "
      "{:.6g} s), set timestep.update_every so it follows the contacts, or check the contact "
      "law's stiffness and viscosities{}",
      engine.timestep(), st.timestep.t_crit, scene.walls.empty() ? "" : " and the walls' kn");
}

// Every ball behind a platen (its centre more than its radius on the far side): the specimen
// fell or was pushed through the wall and the run goes on with nothing loaded (issue 34.10).
void check_fall_through(StabilityGuard& guard, Engine& engine, const MainStageState& st) {
  const int n = engine.ball_count();
  if (n == 0) return;
  for (std::size_t w = 0; w < engine.walls().size(); ++w) {
    if (engine.balls_behind_platen(static_cast<int>(w)) < n) continue;
    guard.trip("fall_through",
               fmt::format("every ball has passed through platen '{}' {}: none is in front of it "
                           "any more, so nothing is loaded; the platen's kn is too soft for the "
                           "balls' speed or gravity (raise the wall kn, lower motion.gravity or "
                           "the wall velocity)",
                           engine.walls()[w].name, stage_step(engine, st)));
  }
}

// A re-estimated timestep that fell below kCollapse of the stage's first one: the estimate
// follows a contact that has gone wrong (a stiffening law, balls crushed together) and the
// run would crawl on in ever smaller steps (issue 34.10).
constexpr double kCollapse = 1e-3;
void check_timestep_collapse(StabilityGuard& guard, const Engine& engine,
                             const MainStageState& st) {
  if (!(st.initial_dt > 0) || st.timestep.dt >= kCollapse * st.initial_dt) return;
  guard.trip("timestep_collapse",
             fmt::format("timestep collapsed {}: the re-estimate gave dt = {:.6g} s, below {} of "
                         "the stage's first {:.6g} s (critical estimate {:.6g} s, limiting ball "
                         "{}); a contact's stiffness grew without bound or balls are crushed "
                         "together: check the contact law and the loading",
                         stage_step(engine, st), st.timestep.dt, kCollapse, st.initial_dt,
                         st.timestep.t_crit, st.timestep.limiting_ball));
}

}  // namespace

StepHorizon main_stage_horizon(const Scene& scene) {
  StepHorizon h;
  if (scene.timestep.update_every > 0)
    h.steps = scene.timestep.update_every;
  else
    h.unbounded = true;
  return h;
}

void run_main_stage(Engine& engine, const Scene& scene, const Recorder& record,
                    MainStageReport& report, const MainStageState* resume, const StageHook& hook) {
  const RunSettings& run = scene.run;
  const std::unique_ptr<Protocol> protocol = make_protocol(scene, engine);
  report = MainStageReport{};
  MainStageState& st = report.state;
  KineticEnergyGuard energy_guard(run.max_kinetic_growth);
  StabilityGuard guard(run);
  BoundaryWork work;
  // The energy balance needs every external source: gravity's work is the balls' potential
  // energy (free balls only: not with clumps under gravity), a deforming box's is not known.
  const Vec3d& g = scene.motion.gravity;
  const Vec3d& rate = scene.domain.strain_rate;
  const bool gravity = g[0] != 0 || g[1] != 0 || g[2] != 0;
  const bool balance =
      rate[0] == 0 && rate[1] == 0 && rate[2] == 0 && !(gravity && engine.clump_count() > 0);
  if (resume) {
    // Wall velocities, removed walls and the timestep are the engine's (restored).
    st = *resume;
    energy_guard.restore(st.guard_records, st.guard_recent);
    work.restore(st.work);
    protocol->restore(st.protocol);
  } else {
    protocol->begin(engine);
    st.length0 = AxialStrainGauge(engine).length0();
    st.start_step = engine.step_count();
    st.start_time = engine.time();
    st.timestep = choose_timestep(engine, scene.timestep, false, main_stage_horizon(scene));
    st.initial_dt = st.timestep.dt;
  }
  const AxialStrainGauge gauge(st.length0);
  // Where the stage ended, whatever ends it: its stop rules, an UnstableRun or the hook's stop
  // signal (an unstable or interrupted run's summary reads it). Filled when this function is
  // left, after the last record.
  struct AtStageEnd {
    std::function<void()> fill;
    ~AtStageEnd() { fill(); }
  } at_end{[&] {
    report.timestep = st.timestep;
    report.steps = engine.step_count() - st.start_step;
    report.simulated_time = engine.time() - st.start_time;
    report.axial_strain = gauge.strain(engine);
    report.servo_error = protocol->control_error();
    report.guard_warnings = guard.warnings();
  }};
  guard.count_from(st.start_step, st.start_time);
  guard.check_start(engine, scene);
  const std::int64_t max_steps = run.steps > 0 ? run.steps : INT64_MAX;

  // The energy check, at every record and every kGuardEvery steps between them. The balls'
  // energy is judged as the leapfrog conserves it: kinetic + stored + potential less the
  // step's excess (Measurements::step_energy_excess), against the initial one plus the walls'
  // work. Left to rounding: 1e-9 of the terms' size; to the start and end of contacts (the
  // force's kink at U = 0 changes the conserved energy by up to (w dt)^2/4 <= (dt/t_crit)^2/2
  // of the pair's energy): (dt/t_crit)^2/2 of the energy supplied, dt/t_crit of the stage's
  // timestep choice (a blow-up outgrows any fixed share).
  auto energy_supplied = [&](const Measurements& m) -> std::optional<double> {
    const double excess = m.step_energy_excess, potential = m.potential_energy;
    const double ratio = st.timestep.safety;
    const double available = st.energy_start + work.state().absolute - potential + excess;
    const double rounding =
        1e-9 * (std::abs(st.energy_start) + work.state().absolute + std::abs(potential) + excess) +
        0.5 * ratio * ratio * std::max(0.0, available);
    return balance ? std::optional<double>(available + rounding) : std::nullopt;
  };
  // Whether the balls hold energy that nothing supplied (the walls' work up to the last check):
  // the overlap check's hint.
  auto created = [&](const Measurements& m) {
    const std::optional<double> supplied = energy_supplied(m);
    return supplied && m.kinetic_energy + m.stored_energy > *supplied;
  };
  auto check_energy = [&](const Measurements& m) {
    work.add(engine, m);
    st.work = work.state();
    const std::optional<double> supplied = energy_supplied(m);
    if (const auto blown = energy_guard.check(m.kinetic_energy, m.stored_energy, supplied))
      guard.trip("kinetic_energy",
                 fmt::format("numerical instability {}: {}; {}", stage_step(engine, st), *blown,
                             energy_hint(engine, scene, st)));
    st.guard_records = energy_guard.records();
    st.guard_recent = energy_guard.recent();
  };
  // Failure (runaway creep): the axial strain rate between records, against an absolute
  // limit and against a multiple of the slowest rate seen so far (the secondary creep rate).
  // The distortional strain stop, judged at the records (where the gauges are read).
  std::string sample_stop;
  auto measure_and_record = [&] {
    const Measurements m = engine.measure();
    guard.check_record(engine, m, created(m));
    const double strain = gauge.strain(engine);
    const std::optional<double> distortional = record(engine, m, strain);
    if (run.max_distortional_strain > 0 && distortional &&
        std::abs(*distortional) >= run.max_distortional_strain)
      sample_stop = fmt::format("|distortional strain| >= run.max_distortional_strain = {}",
                                run.max_distortional_strain);
    if (st.recorded_at < 0)
      st.energy_start =
          m.kinetic_energy + m.stored_energy + m.potential_energy - m.step_energy_excess;
    st.recorded_at = st.done;
    check_fall_through(guard, engine, st);
    check_energy(m);
    // The failure stops judge the specimen's creep, so their window opens at the first record
    // with the load on (Protocol::load_on): before it the strain rate is the loading ramp's,
    // set by the servo's speed (a specimen that collapses on the ramp meets the platen stop
    // below).
    st.load_on = st.load_on || protocol->load_on(engine);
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
  };
  // Between records: the same guards on their own schedule (issue 33.2: a blow-up is caught
  // within kGuardEvery steps whatever run.history_every is).
  auto guard_check = [&] {
    const Measurements m = engine.measure();
    guard.check_record(engine, m, created(m));
    check_fall_through(guard, engine, st);
    check_energy(m);
  };
  if (!resume) {
    protocol->first_control(engine);
    st.protocol = protocol->state();  // into every checkpoint the hook takes
    measure_and_record();
  }
  // Stop checks every few steps keep strain/time limits sharp without a host sync per step.
  constexpr std::int64_t kCheckEvery = 10;
  static_assert(kGuardEvery % kCheckEvery == 0);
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
    if (!sample_stop.empty()) reason = sample_stop;  // (the first record's)
    if (!st.failure.empty()) reason = st.failure;
    if (!reason.empty()) {
      report.stop_reason = reason;
      break;
    }
    std::int64_t chunk = std::min(kCheckEvery, max_steps - done);
    const std::int64_t to_record = run.history_every - done % run.history_every;
    chunk = std::min(chunk, to_record);
    chunk = std::min(chunk, kGuardEvery - done % kGuardEvery);
    chunk = std::min(chunk, protocol->steps_to_control(done));
    if (scene.timestep.update_every > 0) {
      const std::int64_t to_update =
          scene.timestep.update_every - done % scene.timestep.update_every;
      chunk = std::min(chunk, to_update);
    }
    engine.cycle(chunk);
    done += chunk;
    protocol->control(engine, done);
    st.protocol = protocol->state();  // into every checkpoint the hook takes
    if (scene.timestep.update_every > 0 && done % scene.timestep.update_every == 0) {
      st.timestep = choose_timestep(engine, scene.timestep, false, main_stage_horizon(scene));
      guard.check_start(engine, scene);
      check_timestep_collapse(guard, engine, st);
    }
    if (done % run.history_every == 0) {
      measure_and_record();
      // The stage ends at the record that reached the distortional strain limit, before the
      // hook: a run interrupted there cannot resume past it (a failure found by the same
      // record is reported by the checks above instead).
      if (!sample_stop.empty() && st.failure.empty()) {
        report.stop_reason = sample_stop;
        break;
      }
    } else if (done % kGuardEvery == 0) {
      guard_check();
    }
  }
  report.resume_state = st;
  if (report.last_record_off_schedule()) measure_and_record();
}

}  // namespace dem
