// `dem run`: prepares the pack, runs the main stage and writes DIR/history.h5 (flushed as
// it goes) and DIR/summary.json (run figures and a `results` object).
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include "engine/backend.hpp"
#include "output/json.hpp"
#include "scene/scene.hpp"

namespace dem {

struct RunOptions {
  std::string out_dir;
  std::string specimen;  // a prepared specimen file (dem prepare) to start from instead of packing
  bool verbose = true;   // progress lines on stdout
  // Checkpoints (out_dir/checkpoint.h5): every so many main-stage steps and/or wall seconds
  // (0: never), and one at the end when either is set. SIGINT/SIGTERM during the main stage
  // (stop_request()) always end the run with a checkpoint; before it (packing, preparation,
  // which have no checkpoint) they end the process at once.
  std::int64_t checkpoint_every_steps = 0;
  double checkpoint_every_seconds = 0;
  bool resume = false;       // go on from out_dir/checkpoint.h5 (the scene: out_dir/scene.toml)
  bool allow_large = false;  // run a scene above the available memory (check_memory_budget)
};

// The signal that asked the run to stop (0: none); set from a signal handler, read at every
// chunk of steps of the main stage.
std::atomic<int>& stop_request();
// True while the main stage runs: only then can a stop signal be deferred to a checkpoint.
// A handler that finds it false ends the process instead (drivers/run_flags.hpp).
std::atomic<bool>& stop_deferred();

struct RunOutcome {
  int exit_code = 0;    // 0 finished, 3 stopped by a numerical instability, 128 + signal
                        // when interrupted (checkpoint written)
  std::string message;  // why it stopped
  JsonValue summary;
};

// The backend named by scene.run.backend must be compiled in (parse_backend throws).
RunOutcome run_scene(const Scene& scene, const RunOptions& options);

// `dem prepare`: pack and prepare (SPEC 7, bonds included), then write DIR/specimen.h5 and
// DIR/summary.json (the preparation report). Returns the summary.
JsonValue prepare_scene(const Scene& scene, const RunOptions& options);

std::string engine_version();
std::string kokkos_version();

}  // namespace dem
