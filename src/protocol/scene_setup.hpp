// Turns a validated Scene into engine inputs: contact laws (series or direct stiffness,
// SPEC 5.1), walls, engine settings and the packing request.
#pragma once

#include "engine/engine.hpp"
#include "pack/random_pack.hpp"
#include "scene/scene.hpp"

namespace dem {

// K = kA kB / (kA + kB) (SPEC 5.1).
double series_stiffness(double ka, double kb);

LinearLaw ball_contact_law(const Scene& scene);
std::vector<WallState> scene_walls(const Scene& scene);
EngineSettings engine_settings(const Scene& scene, Backend backend);
PackRequest pack_request(const Scene& scene);

}  // namespace dem
