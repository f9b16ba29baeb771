#include "run/run_scene.hpp"

#include <fmt/format.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <stdexcept>

#include "dem_version.hpp"
#include "engine/engine.hpp"
#include "output/run_directory.hpp"
#include "output/specimen_file.hpp"
#include "protocol/stage_runner.hpp"
#include "run/checkpoint_file.hpp"
#include "run/memory_budget.hpp"
#include "run/resume_scene_check.hpp"
#include "run/run_summary.hpp"
#include "run/sample_gauges.hpp"
#include "run/specimen_stage.hpp"
#include "run/stage_outputs.hpp"
#include "scene/show_scene.hpp"

namespace dem {

std::string engine_version() {
  return std::string(DEM_VERSION_STRING) + " (" + DEM_GIT_DESCRIBE + ")";
}

std::string kokkos_version() {
  return fmt::format("{}.{}.{}", KOKKOS_VERSION / 10000, KOKKOS_VERSION / 100 % 100,
                     KOKKOS_VERSION % 100);
}

namespace {

// Stage and progress lines on stdout, flushed so that a log file or pipe follows the run.
Say progress_printer(const RunOptions& opt) {
  return [verbose = opt.verbose](const std::string& line) {
    if (!verbose) return;
    fmt::print("{}\n", line);
    std::fflush(stdout);
  };
}

}  // namespace

std::atomic<int>& stop_request() {
  static std::atomic<int> signal{0};
  return signal;
}

std::atomic<bool>& stop_deferred() {
  static std::atomic<bool> deferred{false};
  return deferred;
}

namespace {

std::string signal_name(int signal) {
  return signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : std::to_string(signal);
}

// The checkpoint of `dem run --resume`, refused (nothing changed in the run directory) when
// unreadable or when the scene differs from the checkpoint's record of it.
RunCheckpoint read_resume_checkpoint(const Scene& scene, const RunOptions& opt,
                                     const std::string& checkpoint_path, const Say& say) {
  RunCheckpoint resumed;
  try {
    resumed = read_checkpoint(checkpoint_path);
  } catch (const std::exception& e) {
    throw std::invalid_argument(fmt::format(
        "--resume {}: the checkpoint {} is unreadable (truncated or corrupted?): {}; nothing "
        "was changed in {}",
        opt.out_dir, checkpoint_path, e.what(), opt.out_dir));
  }
  check_resume_scene(resumed.scene, show_scene(scene), opt.out_dir + "/scene.toml",
                     checkpoint_path);
  // Step and time both of the main stage (the time since its start, as the summary's).
  say(fmt::format("resuming {} at step {} of the main stage (t = {:.6g} s into it)", opt.out_dir,
                  resumed.stage.done, resumed.engine.time - resumed.stage.start_time));
  return resumed;
}

// The parts of every checkpoint fixed at the stage start: the balls and walls there (the
// gauges attach to them), the preparation's summary parts, the scene and the versions.
RunCheckpoint stage_start_record(const Scene& scene, const Engine& engine,
                                 const SpecimenBuild& built) {
  RunCheckpoint start;
  start.start_x = engine.positions();
  for (const WallState& w : engine.walls()) {
    start.start_wall_point.push_back(w.point);
    start.start_wall_radius.push_back(w.radius);
    start.start_wall_active.push_back(w.active ? 1 : 0);
  }
  for (const char* key : {"pack", "preparation", "contacts", "clumps", "specimen_file",
                          "specimen_engine_version", "specimen_preparation"})
    if (const JsonValue* v = json_find(built.preparation, key))
      start.summary.emplace_back(key, json_text(*v, -1));
  start.specimen_source = built.source;
  start.scene = show_scene(scene);
  start.engine_version = engine_version();
  return start;
}

// The engine of a resumed run from its checkpoint; one that does not fit the scene is bad
// input (exit 2), before any output is touched.
void restore_engine(Engine& engine, const EngineCheckpoint& state, const RunOptions& opt,
                    const std::string& checkpoint_path) {
  try {
    engine.restore(state);
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(
        fmt::format("--resume {}: the checkpoint {} does not fit the run's scene {}/scene.toml: {}",
                    opt.out_dir, checkpoint_path, opt.out_dir, e.what()));
  }
}

}  // namespace

// The run as its steps: inputs validated and the directory claimed, the specimen built (or
// the checkpoint read), the outputs opened, the main stage run with its protocol
// (protocol/stage_runner.hpp), the summary written.
RunOutcome run_scene(const Scene& scene, const RunOptions& opt) {
  const Backend backend = parse_backend(scene.run.backend);
  const std::string checkpoint_path = opt.out_dir + "/checkpoint.h5";
  const Say say = progress_printer(opt);

  // Every input is validated and the directory claimed (locked) before any work and before
  // any file in it is touched: a refused run leaves an existing run directory as it was.
  std::optional<Specimen> specimen;
  if (!opt.resume && !opt.specimen.empty()) specimen = read_specimen(opt.specimen);
  if (!opt.resume)
    check_memory_budget(scene, specimen ? static_cast<std::int64_t>(specimen->balls.x.size()) : 0,
                        opt.allow_large);
  const RunDirectoryLock lock(opt.out_dir);
  const auto t0 = std::chrono::steady_clock::now();
  std::optional<RunCheckpoint> resumed;
  if (opt.resume) resumed = read_resume_checkpoint(scene, opt, checkpoint_path, say);
  // The scene translated to the engine, once.
  const EngineSetup setup = engine_setup(scene, backend);
  SpecimenBuild built = resumed    ? resume_specimen(setup, *resumed)
                        : specimen ? load_specimen(scene, setup, *specimen, opt.specimen, say)
                                   : build_specimen(scene, setup, say);
  Engine& engine = *built.engine;
  // A fixed timestep above the critical one is bad input: refuse it before any output.
  if (!resumed) choose_timestep(engine, scene.timestep, false, main_stage_horizon(scene));
  // The gauges attach to the stage's first state (a resumed engine holds it until restored).
  const std::optional<SampleGauges> gauges =
      SampleGauges::attach(engine, scene.run.gauge_thickness);
  if (!gauges && scene.run.max_distortional_strain > 0)
    throw std::invalid_argument(fmt::format(
        "{}: run.max_distortional_strain = {} needs the sample's distortional strain, which "
        "this specimen's gauges cannot measure (see the warning above); set it to 0 or stop on "
        "run.max_axial_strain",
        scene.source, scene.run.max_distortional_strain));
  RunCheckpoint start = stage_start_record(scene, engine, built);
  // A checkpoint that does not fit the scene is refused before any output is touched.
  if (resumed) restore_engine(engine, resumed->engine, opt, checkpoint_path);
  // The resolved scene (extends, overrides and defaults applied): `dem run` can rerun it.
  write_text_file_atomically(opt.out_dir + "/scene.toml", show_scene(scene));
  StageOutputs outputs(scene, opt, engine, gauges, resumed ? &*resumed : nullptr, start, say, t0);
  JsonValue summary = summary_header(scene, backend, engine.ball_count());

  RunOutcome outcome;
  MainStageReport main;
  // From here a stop signal waits for the next hook call (a checkpoint); a signal that
  // arrived during packing or preparation has already ended the process.
  stop_deferred().store(true);
  struct StopDeferral {
    ~StopDeferral() { stop_deferred().store(false); }
  } deferral;
  try {
    run_main_stage(
        engine, scene,
        [&](Engine& e, const Measurements& m, double strain) {
          return outputs.record(e, m, strain);
        },
        main, resumed ? &resumed->stage : nullptr,
        [&](const Engine& e, const MainStageState& st) { outputs.at_chunk(e, st); });
    outcome.message = main.stop_reason;
  } catch (const UnstableRun& err) {
    outcome.exit_code = 3;
    outcome.message = err.what();
  } catch (const RunInterrupted& stop) {
    outcome.exit_code = 128 + stop.signal;
    outcome.message = fmt::format(
        "interrupted by {} at step {} of the main stage; checkpoint {} written, go on with "
        "`dem run --resume {}`",
        signal_name(stop.signal), main.steps, checkpoint_path, opt.out_dir);
  }
  const std::int64_t main_steps = main.steps;
  const bool interrupted = outcome.exit_code > 128;
  outputs.finish(engine, main, outcome.exit_code);
  const StageEnd end{outcome,
                     main,
                     main_steps,
                     outputs.main_wall_s(),
                     outputs.total_wall_s(),
                     resumed.has_value()};
  add_stage_summary(summary, scene, engine, built, start, end, gauges, outputs.series());
  write_json_file_atomically(opt.out_dir + "/summary.json", summary);
  say(fmt::format("{}: {} steps of {:.4g} s in {:.2f} s ({:.3g} particle-steps/s); {}",
                  outcome.exit_code == 0 ? "finished"
                  : interrupted          ? "INTERRUPTED"
                                         : "STOPPED",
                  main_steps, engine.timestep(), end.main_wall_s,
                  particle_steps_per_s(engine.ball_count(), main_steps, end.main_wall_s),
                  outcome.message));
  say(results_table(*json_find(summary, "results")));
  outcome.summary = summary;
  return outcome;
}

JsonValue prepare_scene(const Scene& scene, const RunOptions& opt) {
  const Backend backend = parse_backend(scene.run.backend);
  const Say say = progress_printer(opt);
  if (scene.clumps.enabled) throw std::invalid_argument(kNoClumpSpecimens);
  for (const BallSettings& b : scene.balls)
    if (b.fixed)
      throw std::invalid_argument(
          "a ball of the scene is fixed: specimen files do not store fixed balls yet; run the "
          "scene with `dem run` (docs/ball-files.md)");
  check_memory_budget(scene, 0, opt.allow_large);
  const RunDirectoryLock lock(opt.out_dir);
  const auto t0 = std::chrono::steady_clock::now();
  SpecimenBuild built = build_specimen(scene, engine_setup(scene, backend), say);
  write_text_file_atomically(opt.out_dir + "/scene.toml", show_scene(scene));
  JsonValue summary = summary_header(scene, backend, built.engine->ball_count());
  for (const auto& [key, value] : built.preparation.items()) summary[key] = value;
  summary["wall_time_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_specimen(opt.out_dir + "/specimen.h5", *built.engine, show_scene(scene),
                 json_text(built.preparation), engine_version());
  write_json_file_atomically(opt.out_dir + "/summary.json", summary);
  say(fmt::format("prepared: {}/specimen.h5 ({} balls)", opt.out_dir, built.engine->ball_count()));
  return summary;
}

}  // namespace dem
