// A run's checkpoint, RUN_DIR/checkpoint.h5 (`dem run --checkpoint-every`, SIGINT/SIGTERM,
// `dem run --resume RUN_DIR`): the engine's complete state (Engine::checkpoint), the main
// stage's (MainStageState, with its protocol's own state), the engine at the stage start (the
// radial gauges and measurement spheres attach to it), how many rows of history.h5 and breaks.h5
// and how many snapshots belong to the run so far, and the summary parts of the preparation.
// Written whole to a temporary file and renamed into place, so a reader sees the old or the new
// one, never half. Layout: balls/*, walls/*, contacts/pairs/*, contacts/history/<law array>,
// clumps/<array>, bonds/memory_*, breaks/*, stage/*, start/*, run/* datasets; attributes name the
// law arrays, walls, scene and versions. Host-only.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "engine/engine.hpp"
#include "protocol/stage_runner.hpp"

namespace dem {

struct RunCheckpoint {
  EngineCheckpoint engine;
  MainStageState stage;
  std::vector<Vec3> start_x;  // m, ball positions at the start of the main stage
  std::vector<Vec3> start_wall_point;
  std::vector<double> start_wall_radius;
  std::vector<int> start_wall_active;
  std::int64_t history_rows = 0, break_rows = 0;
  std::int64_t snapshots = 0, next_snapshot = 0;  // written so far; stage step of the next
  double main_wall_s = 0, total_wall_s = 0;       // s, wall time of the run so far
  std::vector<std::pair<std::string, std::string>> summary;  // (summary key, compact JSON)
  std::string specimen_source;
  std::string scene;  // the resolved scene (show_scene) the run started with
  std::string engine_version;
};

void write_checkpoint(const std::string& path, const RunCheckpoint& c);
// Throws std::runtime_error naming the file and the dataset when it cannot be read.
RunCheckpoint read_checkpoint(const std::string& path);

}  // namespace dem
