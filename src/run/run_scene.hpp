// `dem run`: prepares the pack, runs the main stage and writes DIR/history.h5 (flushed as
// it goes) and DIR/summary.json (run figures and a `results` object).
#pragma once

#include <string>

#include "engine/backend.hpp"
#include "output/json_writer.hpp"
#include "scene/scene.hpp"

namespace dem {

struct RunOptions {
  std::string out_dir;
  std::string specimen;  // a prepared specimen file (dem prepare) to start from instead of packing
  bool verbose = true;   // progress lines on stdout
};

struct RunOutcome {
  int exit_code = 0;    // 0 finished, 3 stopped by a numerical instability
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
