// summary.json of `dem run` and `dem prepare` (docs/scene-reference.md "Outputs"): the header
// every summary starts with, the figures of a main stage and its `results`, and the short
// results table printed at the end.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "engine/engine.hpp"
#include "output/json.hpp"
#include "protocol/stage_runner.hpp"
#include "run/checkpoint_file.hpp"
#include "run/run_scene.hpp"
#include "run/sample_gauges.hpp"
#include "run/sample_results.hpp"
#include "run/specimen_stage.hpp"
#include "scene/scene.hpp"

namespace dem {

// Versions, backend, threads, scene, size.
JsonValue summary_header(const Scene& scene, Backend backend, int balls);

// How a main stage ended, for its summary.
struct StageEnd {
  const RunOutcome& outcome;
  const MainStageReport& main;
  std::int64_t steps = 0;  // main-stage steps run
  double main_wall_s = 0, total_wall_s = 0;
  bool resumed = false;
};

// Adds the stage's figures and its `results` to `summary` (after summary_header): status,
// guard, steps, timestep, times, memory, the preparation's parts (`start.summary` of a
// resumed run, else the build's), the final measurements, wall stresses, the triaxial
// stresses and, with gauges, the sample series' strains, fits and moduli.
void add_stage_summary(JsonValue& summary, const Scene& scene, Engine& engine,
                       const SpecimenBuild& built, const RunCheckpoint& start, const StageEnd& end,
                       const std::optional<SampleGauges>& gauges, const SampleSeries& series);

// balls x steps / wall time (0 without wall time).
double particle_steps_per_s(int balls, std::int64_t steps, double wall_s);

// The headline results as a short terminal table.
std::string results_table(const JsonValue& results);

}  // namespace dem
