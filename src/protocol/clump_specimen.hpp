// Protocol C1 (SPEC 9): a clump specimen from a prepared sphere specimen that kept its
// lateral wall. Each sphere becomes a randomly oriented two-ball clump of the same volume
// (clump/clump_template.hpp), the pack settles, the top platen compacts it axially at
// clumps.compaction_stress with the lateral wall fixed, is released in geometric servo stages
// to clumps.release_stress, and the clumps reaching above H = height_to_diameter x D are
// trimmed off, the platen set at H and the pack re-equilibrated at the release stress.
// Bonding and the lateral wall's removal follow as for spheres (SPEC 7 steps 7-8).
#pragma once

#include <cstdint>
#include <memory>

#include "engine/engine.hpp"
#include "protocol/prepare_stage.hpp"
#include "protocol/scene_setup.hpp"
#include "scene/scene.hpp"

namespace dem {

struct ClumpSpecimenReport {
  int clumps = 0;                 // after trimming
  int balls = 0;                  // members, after trimming
  int trimmed = 0;                // clumps removed above the target height
  double compaction_strain = 0;   // platen travel at compaction / height before it
  double top_stress = 0;          // Pa, top platen at the end
  double height = 0;              // m, platen to platen at the end
  double diameter = 0;            // m, lateral wall
  double solid_fraction = 0;      // clump (union) volume / cylinder volume between the platens
  double ball_coordination = 0;   // 2 ball-ball contacts / balls (members of other clumps)
  double clump_coordination = 0;  // 2 clump-clump contacts / clumps
  int unconverged_stages = 0;     // servo stages that ran out of clumps.max_stage_steps
  std::int64_t steps = 0;
  double wall_time_s = 0;
};

// Builds the clump specimen from `spheres` (left as it was); the returned engine has the
// scene's packing law, friction and damping, like a prepared sphere specimen.
std::unique_ptr<Engine> make_clump_specimen(Engine& spheres, const Scene& scene,
                                            const EngineSetup& setup, ClumpSpecimenReport& report,
                                            const PrepareLog& log = {});

}  // namespace dem
