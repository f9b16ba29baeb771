// The stage runner (issue 35): runs the main stage of a scene with the protocol that
// run.protocol names (protocol/protocol_registry.hpp). It owns the chunks of steps, the
// guards (SPEC 4, issue 34), the history records, the checkpoint hook, the timestep updates
// and the stop rules every test shares: run.steps, run.time, run.max_axial_strain,
// run.max_distortional_strain, runaway creep (run.failure_rate_ratio, run.max_strain_rate) and the
// platen collapse.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "engine/engine.hpp"
#include "protocol/axial_gauge.hpp"
#include "protocol/energy_guard.hpp"
#include "protocol/protocol.hpp"
#include "protocol/stability_guard.hpp"
#include "protocol/timestep_choice.hpp"
#include "scene/scene.hpp"

namespace dem {

// Everything of a main stage in progress that is not engine state: with the engine's
// checkpoint it lets the stage resume exactly where it was (src/run/checkpoint_file.hpp).
struct MainStageState {
  std::int64_t done = 0;          // steps of this stage so far
  std::int64_t recorded_at = -1;  // `done` at the last history record
  std::int64_t start_step = 0;    // engine step and time at the stage start
  double start_time = 0;          // s
  double length0 = 0;             // m, axial gauge length at the start
  // Failure criterion: time and strain of the last run.failure_window + 1 records since the
  // load is on (Protocol::load_on: for "compress", from the first record with every servo
  // wall within 5 % of its target, or from the start without servo walls), the slowest
  // strain rate over that span so far (1/s).
  bool load_on = false;
  std::vector<double> recent_time, recent_strain;
  double slowest = 0;
  std::string failure;
  int guard_records = 0;  // kinetic energy guard
  std::vector<double> guard_recent;
  // J, kinetic + stored + potential - step excess at the first record (the leapfrog's
  // conserved energy, src/protocol/stage_runner.cpp)
  double energy_start = 0;
  BoundaryWork::State work;
  TimestepChoice timestep;
  double initial_dt = 0;   // s, the stage's first timestep (the collapse check)
  ProtocolState protocol;  // the protocol's own state (Protocol::state)
};

struct MainStageReport {
  std::int64_t steps = 0;
  double simulated_time = 0;  // s
  double axial_strain = 0;
  std::string stop_reason;
  TimestepChoice timestep;
  double servo_error = 0;  // relative stress error of the controlled walls at the end
  MainStageState state;    // at the end
  // The state an extension of the run goes on from (`dem run --resume` with a later
  // run.steps or run.time): `state` before the record of the last step where that step is
  // off the run.history_every schedule, so that the extended run records what the run done
  // in one go records; `state` otherwise.
  MainStageState resume_state;
  // Whether the last step's record is off the schedule (resume_state precedes it).
  bool last_record_off_schedule() const { return resume_state.recorded_at != resume_state.done; }
  std::vector<std::string> guard_warnings;  // run.guard = "warn": the checks that tripped
};

// How long the main stage's timestep must hold (choose_timestep): timestep.update_every steps,
// else the whole stage (unbounded, whatever its run.steps / run.time: the step does not depend
// on the run's length: a run extended with --resume chooses the step of the longer run in one go).
StepHorizon main_stage_horizon(const Scene& scene);

// Writes one history record; returns the sample's distortional strain E (SPEC 8, Eq. 5.18)
// where the sample gauges measure it (run.max_distortional_strain judges it).
using Recorder =
    std::function<std::optional<double>(Engine&, const Measurements&, double axial_strain)>;

// Called at every chunk boundary of the stage (where a checkpoint can be taken) with the
// stage's state; it may throw to end the stage there.
using StageHook = std::function<void(const Engine&, const MainStageState&)>;

// `record` is called at step 0 of the stage and every run.history_every steps, and at the
// last step (report.last_record_off_schedule() where that is not on the schedule). Throws
// UnstableRun when the numerics fail. With `resume` the stage goes on from that state (the engine
// restored from the same checkpoint) instead of starting. `report` says where the stage ended
// (steps, simulated time, axial strain, timestep, servo error, warnings) also when UnstableRun
// or the hook's exception ended it: the summary of an unstable or interrupted run reads it.
void run_main_stage(Engine& engine, const Scene& scene, const Recorder& record,
                    MainStageReport& report, const MainStageState* resume = nullptr,
                    const StageHook& hook = {});

}  // namespace dem
