// The specimen a main stage starts from: built from the scene (pack, SPEC 7 preparation,
// contact model and bonds) or read from a prepared specimen file (`dem prepare`), so that
// a sweep prepares once. Progress lines go through `say`.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "engine/engine.hpp"
#include "output/json.hpp"
#include "output/specimen_file.hpp"
#include "protocol/clump_specimen.hpp"
#include "protocol/contact_stage.hpp"
#include "protocol/pack_stage.hpp"
#include "protocol/prepare_stage.hpp"
#include "protocol/scene_setup.hpp"
#include "protocol/timestep_choice.hpp"
#include "scene/scene.hpp"

namespace dem {

using Say = std::function<void(const std::string&)>;

struct SpecimenBuild {
  std::unique_ptr<Engine> engine;
  PackReport pack;
  PrepareReport prep;
  std::optional<ClumpSpecimenReport> clumps;  // protocol C1 (clumps.enabled)
  ContactStageReport contacts;
  std::string source;     // "scene" or the specimen file's path
  JsonValue preparation;  // the report (pack, preparation, contacts) as written to outputs
};

// The summary.json record of a timestep choice.
JsonValue timestep_json(const TimestepChoice& t);

// Every specimen builder takes the scene's EngineSetup (engine_setup, made once per run).
SpecimenBuild build_specimen(const Scene& scene, const EngineSetup& setup, const Say& say);
// Clump specimens (C1) are rebuilt by every run: specimen.h5 holds no clumps yet.
inline constexpr const char* kNoClumpSpecimens =
    "clumps.enabled = true: clump specimens are not stored in specimen files yet; run the C1 "
    "scene with `dem run` (it prepares its own specimen), without --specimen";
// The balls, walls and bonds of specimen `s` (read_specimen of `path`, validated there) with
// the scene's materials, contact model and bonds (strengths drawn from the scene's [bonds];
// bond removal applied per the scene).
SpecimenBuild load_specimen(const Scene& scene, const EngineSetup& setup, const Specimen& s,
                            const std::string& path, const Say& say);

struct RunCheckpoint;
// A resumed run (`dem run --resume`): the engine of the scene's law with the checkpoint's
// balls and walls as they were at the start of the main stage (for the gauges); the caller
// then restores the checkpoint into it.
SpecimenBuild resume_specimen(const EngineSetup& setup, const RunCheckpoint& c);

}  // namespace dem
