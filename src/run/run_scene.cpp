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
#include "output/history_writer.hpp"
#include "output/run_directory.hpp"
#include "output/snapshot_writer.hpp"
#include "output/specimen_file.hpp"
#include "pack/random_pack.hpp"
#include "protocol/compress_protocol.hpp"
#include "protocol/contact_stage.hpp"
#include "protocol/pack_stage.hpp"
#include "protocol/prepare_stage.hpp"
#include "protocol/scene_setup.hpp"
#include "protocol/stage_runner.hpp"
#include "run/checkpoint_file.hpp"
#include "run/memory_budget.hpp"
#include "run/precision.hpp"
#include "run/resume_scene_check.hpp"
#include "run/sample_gauges.hpp"
#include "run/sample_results.hpp"
#include "run/specimen_stage.hpp"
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

// Declares the history columns for the engine's walls and box.
void declare_sample_columns(HistoryWriter& h) {
  h.add_column("radial_strain", "1");
  h.add_int_column("radial_gauges_in_contact", "1");
  h.add_column("volumetric_strain", "1");
  h.add_column("distortional_strain", "1");
  for (const char* s : {"spheres/lower/", "spheres/upper/"}) {
    h.add_column(std::string(s) + "porosity", "1");
    h.add_column(std::string(s) + "coordination_number", "1");
    h.add_column(std::string(s) + "mean_stress", "Pa");
  }
}

void write_sample_columns(HistoryWriter& h, const SampleReading& r) {
  h.set("radial_strain", r.radial_strain);
  h.set_int("radial_gauges_in_contact", r.gauges_in_contact);
  h.set("volumetric_strain", r.volumetric_strain);
  h.set("distortional_strain", r.distortional_strain);
  for (const auto& [prefix, m] :
       {std::pair{"spheres/lower/", &r.lower}, {"spheres/upper/", &r.upper}}) {
    h.set(std::string(prefix) + "porosity", m->porosity);
    h.set(std::string(prefix) + "coordination_number", m->coordination);
    h.set(std::string(prefix) + "mean_stress",
          (m->stress[0][0] + m->stress[1][1] + m->stress[2][2]) / 3);
  }
}

void declare_columns(HistoryWriter& h, const Engine& e) {
  h.add_column("time", "s");
  h.add_int_column("step", "1");
  h.add_column("timestep", "s");
  h.add_column("kinetic_energy", "J");
  h.add_column("stored_energy", "J");
  h.add_column("unbalanced_force_ratio", "1");
  h.add_column("mean_unbalanced_force", "N");
  h.add_column("max_unbalanced_force", "N");
  h.add_int_column("contact_count", "1");
  h.add_column("coordination_number", "1");
  h.add_column("axial_strain", "1");
  h.add_int_column("bonds/intact", "1");
  h.add_int_column("bonds/broken", "1");
  h.add_int_column("bonds/removed", "1");
  for (const WallState& w : e.walls()) {
    const std::string g = "walls/" + w.name + "/";
    h.add_column(g + "position", "m", 3);
    h.add_column(g + "force", "N", 3);
    h.add_column(g + "stress", "Pa");
    h.add_int_column(g + "contacts", "1");
    if (w.type == kCylinder) h.add_column(g + "radius", "m");
  }
  h.add_column("box/length", "m", 3);
}

void write_row(HistoryWriter& h, const Engine& e, const Measurements& m, double strain,
               const SampleReading* sample) {
  h.begin_row();
  if (sample) write_sample_columns(h, *sample);
  h.set("time", e.time());
  h.set_int("step", e.step_count());
  h.set("timestep", e.timestep());
  h.set("kinetic_energy", m.kinetic_energy);
  h.set("stored_energy", m.stored_energy);
  h.set("unbalanced_force_ratio", m.unbalanced_ratio);
  h.set("mean_unbalanced_force", m.mean_unbalanced);
  h.set("max_unbalanced_force", m.max_unbalanced);
  h.set_int("contact_count", m.contacts);
  h.set("coordination_number", m.coordination);
  h.set("axial_strain", strain);
  h.set_int("bonds/intact", m.bonds);
  h.set_int("bonds/broken", m.broken_bonds);
  h.set_int("bonds/removed", m.removed_bonds);
  for (std::size_t w = 0; w < e.walls().size(); ++w) {
    const WallState& ws = e.walls()[w];
    const std::string g = "walls/" + ws.name + "/";
    h.set(g + "position", std::span<const double>(ws.point));
    h.set(g + "force", std::span<const double>(m.walls[w].force));
    h.set(g + "stress", m.walls[w].stress);
    h.set_int(g + "contacts", m.walls[w].contacts);
    if (ws.type == kCylinder) h.set(g + "radius", ws.radius);
  }
  const Vec3 len = e.box_length();
  h.set("box/length", std::span<const double>(len));
  h.end_row();
}

// breaks.h5: one row per broken bond (SPEC 5.3), appended as the run goes.
class BreakRecorder {
 public:
  explicit BreakRecorder(const std::string& path) : out_(path) { declare(); }
  // A resumed run: goes on after the first `rows` rows (the engine's first `rows` breaks).
  BreakRecorder(const std::string& path, std::int64_t rows)
      : out_(path, HistoryWriter::AppendAfter{rows}), written_(static_cast<std::size_t>(rows)) {
    declare();
  }
  std::int64_t written() const { return static_cast<std::int64_t>(written_); }
  void append(const Engine& e) {
    const auto& all = e.breaks();
    for (; written_ < all.size(); ++written_) {
      const BreakEvent& b = all[written_];
      out_.begin_row();
      out_.set("time", b.time);
      out_.set_int("ball_i", b.gi);
      out_.set_int("ball_j", b.gj);
      const double x[3] = {b.x, b.y, b.z};
      out_.set("position", std::span<const double>(x, 3));
      out_.set_int("mode", b.mode);
      out_.end_row();
    }
  }
  void flush() { out_.flush(); }

 private:
  void declare() {
    out_.add_column("time", "s");
    out_.add_int_column("ball_i", "1");
    out_.add_int_column("ball_j", "1");
    out_.add_column("position", "m", 3);
    out_.add_int_column("mode", "1");
    out_.set_attribute("mode", "1: tensile failure (phi_n), 2: shear failure (phi_s)");
    out_.set_attribute("ball_ids", "global ball ids (the pack order), smaller first");
  }
  HistoryWriter out_;
  std::size_t written_ = 0;
};

// The headline results as a short terminal table.
std::string results_table(const JsonValue& results) {
  std::string out = "results:";
  auto row = [&](const char* label, const JsonValue* v, const char* unit) {
    if (!v) return;
    const std::string text = v->dump(-1);
    char* end = nullptr;
    const double x = std::strtod(text.c_str(), &end);
    out += end != text.c_str() ? fmt::format("\n  {:<28} {:>12.6g} {}", label, x, unit)
                               : fmt::format("\n  {:<28} {:>12} {}", label, text, unit);
  };
  row("axial strain", results.find("axial_strain"), "");
  row("radial strain", results.find("radial_strain"), "");
  row("volumetric strain H", results.find("volumetric_strain"), "");
  row("distortional strain E", results.find("distortional_strain"), "");
  if (const JsonValue* s = results.find("dilation_gradient"))
    row("dilation gradient s", s->find("slope"), "");
  if (const JsonValue* m = results.find("moduli")) {
    row("Young's modulus E", m->find("young_Pa"), "Pa");
    row("Poisson's ratio", m->find("poisson"), "");
    row("bulk modulus K", m->find("bulk_Pa"), "Pa");
    row("mean-field K (Eq. 5.15)", m->find("mean_field_bulk_Pa"), "Pa");
  }
  row("coordination number", results.find("coordination_number"), "");
  row("bonds intact", results.find("bonds_intact"), "");
  row("bonds broken", results.find("bonds_broken"), "");
  return out;
}

// What every summary.json starts with: versions, backend, threads, scene, size.
JsonValue summary_header(const Scene& scene, Backend backend, int balls) {
  JsonValue summary = JsonValue::object();
  summary["engine_version"] = engine_version();
  summary["kokkos_version"] = kokkos_version();
  summary["backend"] = backend_name(backend);
  summary["threads"] = backend_concurrency(backend);
  summary["precision"] = built_precision();  // of state and forces; sums are double
  summary["scene"] = scene.source;
  summary["run_name"] = scene.run.name;
  summary["n_particles"] = balls;
  return summary;
}

}  // namespace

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

struct RunInterrupted {
  int signal;
};

std::string signal_name(int signal) {
  return signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : std::to_string(signal);
}

}  // namespace

RunOutcome run_scene(const Scene& scene, const RunOptions& opt) {
  const Backend backend = parse_backend(scene.run.backend);
  const std::string history_path = opt.out_dir + "/history.h5";
  const std::string summary_path = opt.out_dir + "/summary.json";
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
  if (opt.resume) {
    try {
      resumed = read_checkpoint(checkpoint_path);
    } catch (const std::exception& e) {
      throw std::invalid_argument(fmt::format(
          "--resume {}: the checkpoint {} is unreadable (truncated or corrupted?): {}; nothing "
          "was changed in {}",
          opt.out_dir, checkpoint_path, e.what(), opt.out_dir));
    }
    check_resume_scene(resumed->scene, show_scene(scene), opt.out_dir + "/scene.toml",
                       checkpoint_path);
    // Step and time both of the main stage (the time since its start, as the summary's).
    say(fmt::format("resuming {} at step {} of the main stage (t = {:.6g} s into it)", opt.out_dir,
                    resumed->stage.done, resumed->engine.time - resumed->stage.start_time));
  }
  SpecimenBuild built = resumed    ? resume_specimen(scene, backend, *resumed)
                        : specimen ? load_specimen(scene, backend, *specimen, opt.specimen, say)
                                   : build_specimen(scene, backend, say);
  Engine& engine = *built.engine;
  // A fixed timestep above the critical one is bad input: refuse it before any output.
  if (!resumed) choose_timestep(engine, scene.timestep, false, main_stage_horizon(scene));
  // The gauges attach to the stage's first state (a resumed engine holds it until restored).
  const std::optional<SampleGauges> gauges =
      SampleGauges::attach(engine, scene.run.gauge_thickness);
  RunCheckpoint start;  // the parts of every checkpoint fixed at the stage start
  start.start_x = engine.positions();
  for (const WallState& w : engine.walls()) {
    start.start_wall_point.push_back(w.point);
    start.start_wall_radius.push_back(w.radius);
    start.start_wall_active.push_back(w.active ? 1 : 0);
  }
  for (const char* key : {"pack", "preparation", "contacts", "clumps", "specimen_file",
                          "specimen_engine_version", "specimen_preparation"})
    if (const JsonValue* v = built.preparation.find(key))
      start.summary.emplace_back(key, v->dump(-1));
  start.specimen_source = built.source;
  start.scene = show_scene(scene);
  start.engine_version = engine_version();
  // A checkpoint that does not fit the scene is refused before any output is touched.
  if (resumed) {
    try {
      engine.restore(resumed->engine);
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument(fmt::format(
          "--resume {}: the checkpoint {} does not fit the run's scene {}/scene.toml: {}",
          opt.out_dir, checkpoint_path, opt.out_dir, e.what()));
    }
  }
  // The resolved scene (extends, overrides and defaults applied): `dem run` can rerun it.
  write_text_file_atomically(opt.out_dir + "/scene.toml", show_scene(scene));
  HistoryWriter history =
      resumed ? HistoryWriter(history_path, {resumed->history_rows}) : HistoryWriter(history_path);
  declare_columns(history, engine);
  if (gauges) declare_sample_columns(history);
  SampleSeries series(engine.wall_index("top"), engine.wall_index("bottom"));
  if (resumed && gauges)
    series.restore(history_path, resumed->history_rows,
                   gauges->read(engine, AxialStrainGauge(resumed->stage.length0).strain(engine)));
  std::optional<BreakRecorder> breaks;
  if (scene.bonds.enabled) {
    if (resumed)
      breaks.emplace(opt.out_dir + "/breaks.h5", resumed->break_rows);
    else
      breaks.emplace(opt.out_dir + "/breaks.h5");
  }
  history.set_attribute("engine_version", engine_version());
  history.set_attribute("scene", show_scene(scene));

  JsonValue summary = summary_header(scene, backend, engine.ball_count());

  RunOutcome outcome;
  MainStageReport main;
  // Progress on the terminal: at most one line every 2 s of wall time.
  const auto stage_start = std::chrono::steady_clock::now();
  auto last_progress = stage_start;
  const double t_start = resumed ? resumed->stage.start_time : engine.time();
  const std::int64_t step_start = resumed ? resumed->stage.start_step : engine.step_count();
  const double wall_before = resumed ? resumed->main_wall_s : 0.0;
  const double total_before = resumed ? resumed->total_wall_s : 0.0;
  auto progress = [&](const Engine& e, double strain) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_progress < std::chrono::seconds(2)) return;
    last_progress = now;
    const double wall = std::chrono::duration<double>(now - stage_start).count();
    const double sim = e.time() - t_start;
    const double rate = wall > 0 ? (e.step_count() - step_start) / wall : 0.0;
    std::string left;
    if (scene.run.time > 0 && sim > 0)
      left = fmt::format(", about {:.0f} s left", wall * (scene.run.time - sim) / sim);
    else if (scene.run.steps > 0 && rate > 0)
      left = fmt::format(", about {:.0f} s left",
                         (scene.run.steps - (e.step_count() - step_start)) / rate);
    say(fmt::format("  main stage: t = {:.4g} s, step {}, axial strain {:.4g}, {:.0f} steps/s{}",
                    sim, e.step_count() - step_start, strain, rate, left));
  };
  // Snapshots at the start, at the first record after every snapshot_every steps, at the end.
  std::optional<SnapshotWriter> snapshots;
  std::int64_t next_snapshot = resumed ? resumed->next_snapshot : scene.run.snapshot_every;
  if (scene.run.snapshot_every > 0) {
    if (resumed) {
      snapshots.emplace(opt.out_dir, static_cast<int>(resumed->snapshots));
    } else {
      snapshots.emplace(opt.out_dir);
      snapshots->write(engine);
    }
  }
  const auto t1 = std::chrono::steady_clock::now();
  auto seconds_since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  // How far the history and the snapshots have got: a checkpoint's resumed run keeps these
  // and rewrites what follows.
  struct OutputMarks {
    std::int64_t history_rows = 0, snapshots = 0, next_snapshot = 0;
  };
  auto marks_now = [&] {
    return OutputMarks{history.rows(), snapshots ? snapshots->count() : 0, next_snapshot};
  };
  // Checkpoints: after flushing the histories, so the rows they count are on disk.
  auto write_checkpoint_now = [&](const Engine& e, const MainStageState& st,
                                  const OutputMarks& marks) {
    history.flush();
    if (breaks) breaks->flush();
    RunCheckpoint c = start;
    c.engine = e.checkpoint();
    c.stage = st;
    c.history_rows = marks.history_rows;
    c.break_rows = breaks ? breaks->written() : 0;
    c.snapshots = marks.snapshots;
    c.next_snapshot = marks.next_snapshot;
    c.main_wall_s = wall_before + seconds_since(t1);
    c.total_wall_s = total_before + seconds_since(t0);
    write_checkpoint(checkpoint_path, c);
  };
  // (A resumed run ends with a checkpoint too, so it can be extended again.)
  const bool checkpointing =
      opt.checkpoint_every_steps > 0 || opt.checkpoint_every_seconds > 0 || resumed;
  std::int64_t next_checkpoint_step =
      opt.checkpoint_every_steps > 0
          ? ((resumed ? resumed->stage.done : 0) / opt.checkpoint_every_steps + 1) *
                opt.checkpoint_every_steps
          : INT64_MAX;
  auto last_checkpoint = std::chrono::steady_clock::now();
  const StageHook hook = [&](const Engine& e, const MainStageState& st) {
    if (const int signal = stop_request().load()) {
      write_checkpoint_now(e, st, marks_now());
      throw RunInterrupted{signal};
    }
    const bool by_steps = st.done >= next_checkpoint_step;
    const bool by_time = opt.checkpoint_every_seconds > 0 &&
                         seconds_since(last_checkpoint) >= opt.checkpoint_every_seconds;
    if (!by_steps && !by_time) return;
    write_checkpoint_now(e, st, marks_now());
    while (next_checkpoint_step <= st.done) next_checkpoint_step += opt.checkpoint_every_steps;
    last_checkpoint = std::chrono::steady_clock::now();
  };
  std::int64_t main_steps = 0;
  OutputMarks before_last_record;
  // From here a stop signal waits for the next hook call (a checkpoint); a signal that
  // arrived during packing or preparation has already ended the process.
  stop_deferred().store(true);
  struct StopDeferral {
    ~StopDeferral() { stop_deferred().store(false); }
  } deferral;
  try {
    main = run_main_stage(
        engine, scene,
        [&](Engine& e, const Measurements& m, double strain) {
          before_last_record = marks_now();
          std::optional<SampleReading> reading;
          if (gauges) {
            reading = gauges->read(e, strain);
            series.add(strain, *reading, m);
          }
          write_row(history, e, m, strain, reading ? &*reading : nullptr);
          if (breaks) breaks->append(e);
          if (snapshots && e.step_count() - step_start >= next_snapshot) {
            snapshots->write(e);
            next_snapshot += scene.run.snapshot_every;
          }
          progress(e, strain);
        },
        resumed ? &resumed->stage : nullptr, hook);
    main_steps = main.steps;
    outcome.message = main.stop_reason;
  } catch (const UnstableRun& err) {
    outcome.exit_code = 3;
    outcome.message = err.what();
    main_steps = engine.step_count() - step_start;
  } catch (const RunInterrupted& stop) {
    outcome.exit_code = 128 + stop.signal;
    outcome.message = fmt::format(
        "interrupted by {} at step {} of the main stage; checkpoint {} written, go on with "
        "`dem run --resume {}`",
        signal_name(stop.signal), engine.step_count() - step_start, checkpoint_path, opt.out_dir);
    main_steps = engine.step_count() - step_start;
  }
  const bool interrupted = outcome.exit_code > 128;
  // What an extension keeps (the end checkpoint below): the outputs before the record of an
  // off-schedule last step, and never the end snapshot, which the longer run does not take.
  const OutputMarks kept_by_extension =
      main.last_record_off_schedule() ? before_last_record : marks_now();
  if (breaks) {
    breaks->append(engine);
    breaks->flush();
  }
  // (Not twice at one step: the last record may have taken one.)
  if (snapshots && !interrupted && snapshots->last_step() != engine.step_count())
    snapshots->write(engine);
  history.flush();
  // A finished run with checkpoints ends with one, so it can be extended (--resume with a
  // later run.steps / run.time) to what one longer run records, fits and snapshots.
  if (checkpointing && outcome.exit_code == 0)
    write_checkpoint_now(engine, main.resume_state, kept_by_extension);
  const double main_wall = wall_before + seconds_since(t1);
  const double total_wall = total_before + seconds_since(t0);

  summary["status"] = outcome.exit_code == 0 ? "finished"
                      : interrupted          ? "interrupted"
                                             : "unstable";
  summary["resumed"] = resumed.has_value();
  summary["stop_reason"] = outcome.message;
  JsonValue guard = JsonValue::object();
  guard["mode"] = scene.run.guard;
  JsonValue warned = JsonValue::array();
  for (const std::string& w : main.guard_warnings) warned.push_back(w);
  guard["warnings"] = warned;
  summary["guard"] = guard;
  summary["n_steps"] = main_steps;
  summary["timestep_s"] = engine.timestep();
  summary["timestep"] = timestep_json(main.timestep);
  summary["simulated_time_s"] = main.simulated_time;
  summary["wall_time_s"] = main_wall;
  const double pps =
      main_wall > 0 ? static_cast<double>(engine.ball_count()) * main_steps / main_wall : 0.0;
  summary["particle_steps_per_s"] = pps;
  summary["total_wall_time_s"] = total_wall;
  summary["neighbour_builds"] = engine.neighbour_builds();
  {  // Bytes the engine holds at the end (docs/performance.md, memory per ball).
    JsonValue memory = JsonValue::object();
    const double balls = static_cast<double>(engine.particles().bytes());
    const double contacts = static_cast<double>(engine.contact_bytes());
    memory["ball_arrays_bytes"] = balls;
    memory["contact_bytes"] = contacts;
    memory["bytes_per_ball"] =
        engine.ball_count() > 0 ? (balls + contacts) / engine.ball_count() : 0.0;
    summary["memory"] = memory;
  }
  summary["local_damping"] = scene.motion.local_damping;
  summary["density_scale"] = scene.material.density_scale;
  summary["specimen_source"] = built.source;
  if (resumed)
    for (const auto& [key, json] : start.summary) summary[key] = JsonValue::raw(json);
  else
    for (const auto& [key, json] : start.summary) summary[key] = *built.preparation.find(key);

  const Measurements m = engine.measure();
  JsonValue results = JsonValue::object();
  results["axial_strain"] = AxialStrainGauge(engine).available() ? main.axial_strain : 0.0;
  results["coordination_number"] = m.coordination;
  results["contact_count"] = m.contacts;
  results["unbalanced_force_ratio"] = m.unbalanced_ratio;
  results["mean_unbalanced_force_N"] = m.mean_unbalanced;
  results["max_unbalanced_force_N"] = m.max_unbalanced;
  results["kinetic_energy_J"] = m.kinetic_energy;
  results["bonds_intact"] = m.bonds;
  results["bonds_broken"] = m.broken_bonds;
  JsonValue walls = JsonValue::object();
  for (std::size_t w = 0; w < engine.walls().size(); ++w) {
    JsonValue wj = JsonValue::object();
    wj["stress_Pa"] = m.walls[w].stress;
    wj["contacts"] = m.walls[w].contacts;
    wj["active"] = engine.walls()[w].active;
    walls[engine.walls()[w].name] = wj;
  }
  results["walls"] = walls;
  const int top = engine.wall_index("top"), lateral = engine.wall_index("lateral");
  if (scene.run.deviator_stress > 0 && top >= 0 && lateral >= 0) {
    // Measured triaxial stresses (Eq. 7.1-7.2) from the platen and cylinder stresses.
    const double s33 = m.walls[top].stress, p = m.walls[lateral].stress;
    JsonValue t = JsonValue::object();
    t["confining_stress_Pa"] = p;
    t["axial_stress_Pa"] = s33;
    t["deviator_stress_Pa"] = s33 - p;
    t["mean_stress_Pa"] = (s33 + 2 * p) / 3;
    t["stress_ratio"] = s33 - p != 0 ? (s33 + 2 * p) / (3 * (s33 - p)) : 0.0;
    t["target_confining_stress_Pa"] = confining_stress(scene.run);
    results["triaxial"] = t;
  }
  if (gauges) series.report(results, scene);
  summary["results"] = results;
  write_json_file_atomically(summary_path, summary);
  say(fmt::format("{}: {} steps of {:.4g} s in {:.2f} s ({:.3g} particle-steps/s); {}",
                  outcome.exit_code == 0 ? "finished"
                  : interrupted          ? "INTERRUPTED"
                                         : "STOPPED",
                  main_steps, engine.timestep(), main_wall, pps, outcome.message));
  say(results_table(results));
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
  SpecimenBuild built = build_specimen(scene, backend, say);
  write_text_file_atomically(opt.out_dir + "/scene.toml", show_scene(scene));
  JsonValue summary = summary_header(scene, backend, built.engine->ball_count());
  for (const auto& [key, value] : built.preparation.as_object()) summary[key] = value;
  summary["wall_time_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_specimen(opt.out_dir + "/specimen.h5", *built.engine, show_scene(scene),
                 built.preparation.dump(), engine_version());
  write_json_file_atomically(opt.out_dir + "/summary.json", summary);
  say(fmt::format("prepared: {}/specimen.h5 ({} balls)", opt.out_dir, built.engine->ball_count()));
  return summary;
}

}  // namespace dem
