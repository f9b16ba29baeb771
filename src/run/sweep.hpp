// `dem sweep SCENE --vary key.path=v1,v2,... [--vary ...]`: the Cartesian product of the
// varied values, one run directory per member under DIR, DIR/sweep.csv (one row per member,
// rewritten after each) and overlay figures (tools/dem_sweep_plot.py). When every varied key
// leaves the specimen as it is (contact law, bonds, motion, timestep, neighbour, the run
// settings but its seed, material friction, Kc/Kt, density scaling and the walls' prescribed
// main-stage velocities), the specimen is
// prepared once into DIR/specimen and every member starts from it.
#pragma once

#include <string>
#include <vector>

#include "run/run_scene.hpp"
#include "scene/scene.hpp"

namespace dem {

struct SweepAxis {
  std::string key;                  // scene key path, as for --set
  std::vector<std::string> values;  // TOML values
};
// "key.path=v1,v2,...": commas inside [...] or "..." do not split. Throws
// std::invalid_argument naming --vary on a malformed text.
SweepAxis parse_vary(const std::string& text);

struct SweepMember {
  std::string name;                    // directory name under the sweep directory
  std::vector<std::string> overrides;  // key=value, one per axis
};
std::vector<SweepMember> sweep_members(const std::vector<SweepAxis>& axes);

// True when no varied key changes what `dem prepare` builds.
bool sweep_reuses_specimen(const std::vector<SweepAxis>& axes);

struct SweepOptions {
  std::string scene_path;              // empty: the embedded default scene
  std::vector<std::string> overrides;  // --set, applied to every member
  std::vector<SweepAxis> axes;
  std::string out_dir;
  int threads = 0;           // --threads of members run by the sibling executable (run.precision)
  bool allow_large = false;  // --allow-large: members above the memory bound run anyway
};
// What one member ran: its run directory and outcome (summary.json as written).
struct SweepResult {
  SweepMember member;
  std::string out_dir;
  RunOutcome outcome;
};
// Validates every member's scene before anything runs; returns the worst member exit code.
// `results`, when given, receives one entry per member in order.
int run_sweep(const SweepOptions& options, std::vector<SweepResult>* results = nullptr);

}  // namespace dem
