// What a run writes while its main stage runs (SPEC 8, docs/scene-reference.md "Outputs"):
// the rows of history.h5 (with the sample gauges' columns), breaks.h5, the snapshots, the
// checkpoints (every --checkpoint-every steps or seconds, at a stop signal, at the end) and
// the progress line. A resumed run goes on after the rows, breaks and snapshots its
// checkpoint counted. run_scene hands record() and at_chunk() to the stage runner.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "engine/engine.hpp"
#include "output/history_writer.hpp"
#include "output/snapshot_writer.hpp"
#include "protocol/stage_runner.hpp"
#include "run/checkpoint_file.hpp"
#include "run/run_scene.hpp"
#include "run/sample_gauges.hpp"
#include "run/sample_results.hpp"
#include "run/specimen_stage.hpp"

namespace dem {

// The main stage's progress line, "main stage: t = ..., step ..., axial strain ..., N steps/s,
// about S s left". The rate and the time left come from this piece of the run (since this
// process started the stage or resumed it): the pieces before it took wall time this
// process did not see.
struct MainStageProgress {
  double sim_s = 0;                    // simulated time since the stage start
  std::int64_t steps = 0;              // steps since the stage start
  double strain = 0;                   // axial strain
  double piece_wall_s = 0;             // wall time of this piece
  std::int64_t piece_steps = 0;        // steps of this piece
  double piece_sim_s = 0;              // simulated time of this piece
  std::optional<double> distortional;  // E (SPEC 8), where the sample gauges read it
};
// run_time / run_steps: the scene's run.time / run.steps (0: not set); strain_stop: the scene
// also stops on a strain (run.max_axial_strain, run.max_distortional_strain), so the time
// left to run.time / run.steps is at most what is left.
std::string progress_line(const MainStageProgress& p, double run_time, std::int64_t run_steps,
                          bool strain_stop = false);

// A stop signal taken at a chunk boundary, after its checkpoint was written.
struct RunInterrupted {
  int signal;
};

// breaks.h5: one row per broken bond (SPEC 5.3), appended as the run goes.
class BreakRecorder {
 public:
  explicit BreakRecorder(const std::string& path);
  // A resumed run: goes on after the first `rows` rows (the engine's first `rows` breaks).
  BreakRecorder(const std::string& path, std::int64_t rows);
  std::int64_t written() const { return static_cast<std::int64_t>(written_); }
  void append(const Engine& e);
  void flush() { out_.flush(); }

 private:
  void declare();
  HistoryWriter out_;
  std::size_t written_ = 0;
};

class StageOutputs {
 public:
  using Clock = std::chrono::steady_clock;
  // Opens the run directory's outputs for the stage (new, or after a resumed run's marks).
  // `start`: the parts of every checkpoint fixed at the stage start; `t0`: when the run began.
  StageOutputs(const Scene& scene, const RunOptions& opt, const Engine& engine,
               const std::optional<SampleGauges>& gauges, const RunCheckpoint* resumed,
               RunCheckpoint start, Say say, Clock::time_point t0);

  // The stage runner's Recorder: a history row, the new breaks, a due snapshot, progress;
  // returns the sample's distortional strain where the gauges read it.
  std::optional<double> record(Engine& e, const Measurements& m, double strain);
  // The stage runner's StageHook: a stop signal (checkpoint, then RunInterrupted) or a due
  // checkpoint.
  void at_chunk(const Engine& e, const MainStageState& st);
  // After the stage ended with `exit_code`: the last breaks, the end snapshot, and where the
  // run finished with checkpoints, the end checkpoint an extension goes on from.
  void finish(const Engine& engine, const MainStageReport& main, int exit_code);

  const SampleSeries& series() const { return series_; }
  double main_wall_s() const;   // the stage's wall time, resumed parts included
  double total_wall_s() const;  // the run's, preparation included

 private:
  // How far the history and the snapshots have got: a checkpoint's resumed run keeps these
  // and rewrites what follows.
  struct Marks {
    std::int64_t history_rows = 0, snapshots = 0, next_snapshot = 0;
  };
  Marks marks_now() const;
  void write_checkpoint_now(const Engine& e, const MainStageState& st, const Marks& marks);
  void progress(const Engine& e, double strain, std::optional<double> distortional);

  const Scene& scene_;
  const RunOptions& opt_;
  const std::optional<SampleGauges>& gauges_;
  RunCheckpoint start_;
  Say say_;
  std::string checkpoint_path_;
  HistoryWriter history_;
  SampleSeries series_;
  std::optional<BreakRecorder> breaks_;
  std::optional<SnapshotWriter> snapshots_;
  std::int64_t next_snapshot_ = 0;
  double t_start_ = 0;                         // s, simulated time at the stage start
  std::int64_t step_start_ = 0;                // engine step at the stage start
  double piece_t_start_ = 0;                   // s, simulated time when this process began it
  std::int64_t piece_step_start_ = 0;          // engine step when this process began it
  double wall_before_ = 0, total_before_ = 0;  // s, of the runs a resumed one goes on from
  Clock::time_point t0_, stage_start_, last_progress_, t1_, last_checkpoint_;
  bool checkpointing_ = false;
  std::int64_t next_checkpoint_step_ = INT64_MAX;
  Marks before_last_record_;
};

}  // namespace dem
