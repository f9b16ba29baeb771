#include "run/stage_outputs.hpp"

#include <fmt/format.h>

#include <span>
#include <utility>

#include "output/run_directory.hpp"
#include "scene/show_scene.hpp"

namespace dem {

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

}  // namespace

BreakRecorder::BreakRecorder(const std::string& path) : out_(path) { declare(); }

BreakRecorder::BreakRecorder(const std::string& path, std::int64_t rows)
    : out_(path, HistoryWriter::AppendAfter{rows}), written_(static_cast<std::size_t>(rows)) {
  declare();
}

void BreakRecorder::append(const Engine& e) {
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

void BreakRecorder::declare() {
  out_.add_column("time", "s");
  out_.add_int_column("ball_i", "1");
  out_.add_int_column("ball_j", "1");
  out_.add_column("position", "m", 3);
  out_.add_int_column("mode", "1");
  out_.set_attribute("mode", "1: tensile failure (phi_n), 2: shear failure (phi_s)");
  out_.set_attribute("ball_ids", "global ball ids (the pack order), smaller first");
}

namespace {
double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
}  // namespace

StageOutputs::StageOutputs(const Scene& scene, const RunOptions& opt, const Engine& engine,
                           const std::optional<SampleGauges>& gauges, const RunCheckpoint* resumed,
                           RunCheckpoint start, Say say, Clock::time_point t0)
    : scene_(scene),
      opt_(opt),
      gauges_(gauges),
      start_(std::move(start)),
      say_(std::move(say)),
      checkpoint_path_(opt.out_dir + "/checkpoint.h5"),
      history_(resumed ? HistoryWriter(opt.out_dir + "/history.h5", {resumed->history_rows})
                       : HistoryWriter(opt.out_dir + "/history.h5")),
      series_(engine.wall_index("top"), engine.wall_index("bottom")),
      t0_(t0) {
  declare_columns(history_, engine);
  if (gauges_) declare_sample_columns(history_);
  if (resumed && gauges_)
    series_.restore(opt.out_dir + "/history.h5", resumed->history_rows,
                    gauges_->read(engine, AxialStrainGauge(resumed->stage.length0).strain(engine)));
  if (scene.bonds.enabled) {
    if (resumed)
      breaks_.emplace(opt.out_dir + "/breaks.h5", resumed->break_rows);
    else
      breaks_.emplace(opt.out_dir + "/breaks.h5");
  }
  history_.set_attribute("engine_version", engine_version());
  history_.set_attribute("scene", show_scene(scene));
  // Progress on the terminal: at most one line every 2 s of wall time.
  stage_start_ = Clock::now();
  last_progress_ = stage_start_;
  t_start_ = resumed ? resumed->stage.start_time : engine.time();
  step_start_ = resumed ? resumed->stage.start_step : engine.step_count();
  piece_t_start_ = engine.time();
  piece_step_start_ = engine.step_count();
  wall_before_ = resumed ? resumed->main_wall_s : 0.0;
  total_before_ = resumed ? resumed->total_wall_s : 0.0;
  // Snapshots at the start, at the first record after every snapshot_every steps, at the end.
  next_snapshot_ = resumed ? resumed->next_snapshot : scene.run.snapshot_every;
  if (scene.run.snapshot_every > 0) {
    if (resumed) {
      snapshots_.emplace(opt.out_dir, static_cast<int>(resumed->snapshots));
    } else {
      snapshots_.emplace(opt.out_dir);
      snapshots_->write(engine);
    }
  }
  t1_ = Clock::now();
  // (A resumed run ends with a checkpoint too, so it can be extended again.)
  checkpointing_ = opt.checkpoint_every_steps > 0 || opt.checkpoint_every_seconds > 0 || resumed;
  if (opt.checkpoint_every_steps > 0)
    next_checkpoint_step_ = ((resumed ? resumed->stage.done : 0) / opt.checkpoint_every_steps + 1) *
                            opt.checkpoint_every_steps;
  last_checkpoint_ = Clock::now();
}

double StageOutputs::main_wall_s() const { return wall_before_ + seconds_since(t1_); }
double StageOutputs::total_wall_s() const { return total_before_ + seconds_since(t0_); }

StageOutputs::Marks StageOutputs::marks_now() const {
  return Marks{history_.rows(), snapshots_ ? snapshots_->count() : 0, next_snapshot_};
}

std::string progress_line(const MainStageProgress& p, double run_time, std::int64_t run_steps,
                          bool strain_stop) {
  const double rate = p.piece_wall_s > 0 ? p.piece_steps / p.piece_wall_s : 0.0;
  double left_s = -1;
  if (run_time > 0 && p.piece_sim_s > 0)
    left_s = p.piece_wall_s * (run_time - p.sim_s) / p.piece_sim_s;
  else if (run_steps > 0 && rate > 0)
    left_s = (run_steps - p.steps) / rate;
  std::string left;
  if (left_s >= 0)
    left = strain_stop
               ? fmt::format(", at most about {:.0f} s left (a strain stop may come first)", left_s)
               : fmt::format(", about {:.0f} s left", left_s);
  const std::string e = p.distortional ? fmt::format(", E {:.4g}", *p.distortional) : "";
  return fmt::format("  main stage: t = {:.4g} s, step {}, axial strain {:.4g}{}, {:.0f} steps/s{}",
                     p.sim_s, p.steps, p.strain, e, rate, left);
}

void StageOutputs::progress(const Engine& e, double strain, std::optional<double> distortional) {
  const auto now = Clock::now();
  if (now - last_progress_ < std::chrono::seconds(2)) return;
  last_progress_ = now;
  const RunSettings& run = scene_.run;
  say_(progress_line({e.time() - t_start_, e.step_count() - step_start_, strain,
                      std::chrono::duration<double>(now - stage_start_).count(),
                      e.step_count() - piece_step_start_, e.time() - piece_t_start_, distortional},
                     run.time, run.steps,
                     run.max_axial_strain > 0 || run.max_distortional_strain > 0));
}

std::optional<double> StageOutputs::record(Engine& e, const Measurements& m, double strain) {
  before_last_record_ = marks_now();
  std::optional<SampleReading> reading;
  if (gauges_) {
    reading = gauges_->read(e, strain);
    series_.add(strain, *reading, m);
  }
  write_row(history_, e, m, strain, reading ? &*reading : nullptr);
  if (breaks_) breaks_->append(e);
  if (snapshots_ && e.step_count() - step_start_ >= next_snapshot_) {
    snapshots_->write(e);
    next_snapshot_ += scene_.run.snapshot_every;
  }
  const std::optional<double> distortional =
      reading ? std::optional<double>(reading->distortional_strain) : std::nullopt;
  progress(e, strain, distortional);
  return distortional;
}

// After flushing the histories, so the rows a checkpoint counts are on disk.
void StageOutputs::write_checkpoint_now(const Engine& e, const MainStageState& st,
                                        const Marks& marks) {
  history_.flush();
  if (breaks_) breaks_->flush();
  RunCheckpoint c = start_;
  c.engine = e.checkpoint();
  c.stage = st;
  c.history_rows = marks.history_rows;
  c.break_rows = breaks_ ? breaks_->written() : 0;
  c.snapshots = marks.snapshots;
  c.next_snapshot = marks.next_snapshot;
  c.main_wall_s = main_wall_s();
  c.total_wall_s = total_wall_s();
  write_checkpoint(checkpoint_path_, c);
}

void StageOutputs::at_chunk(const Engine& e, const MainStageState& st) {
  if (const int signal = stop_request().load()) {
    write_checkpoint_now(e, st, marks_now());
    throw RunInterrupted{signal};
  }
  const bool by_steps = st.done >= next_checkpoint_step_;
  const bool by_time = opt_.checkpoint_every_seconds > 0 &&
                       seconds_since(last_checkpoint_) >= opt_.checkpoint_every_seconds;
  if (!by_steps && !by_time) return;
  write_checkpoint_now(e, st, marks_now());
  while (next_checkpoint_step_ <= st.done) next_checkpoint_step_ += opt_.checkpoint_every_steps;
  last_checkpoint_ = Clock::now();
}

void StageOutputs::finish(const Engine& engine, const MainStageReport& main, int exit_code) {
  const bool interrupted = exit_code > 128;
  // What an extension keeps (the end checkpoint below): the outputs before the record of an
  // off-schedule last step, and never the end snapshot, which the longer run does not take.
  const Marks kept_by_extension =
      main.last_record_off_schedule() ? before_last_record_ : marks_now();
  if (breaks_) {
    breaks_->append(engine);
    breaks_->flush();
  }
  // (Not twice at one step: the last record may have taken one.)
  if (snapshots_ && !interrupted && snapshots_->last_step() != engine.step_count())
    snapshots_->write(engine);
  history_.flush();
  // A finished run with checkpoints ends with one, so it can be extended (--resume with a
  // later run.steps / run.time) to what one longer run records, fits and snapshots.
  if (checkpointing_ && exit_code == 0)
    write_checkpoint_now(engine, main.resume_state, kept_by_extension);
}
}  // namespace dem
