// Turns a validated Scene into engine inputs: contact laws (series or direct stiffness,
// SPEC 5.1), walls, engine settings and the packing request.
#pragma once

#include <memory>
#include <vector>

#include "engine/engine.hpp"
#include "pack/random_pack.hpp"
#include "scene/scene.hpp"

namespace dem {

// K = kA kB / (kA + kB) (SPEC 5.1).
double series_stiffness(double ka, double kb);

// The linear law of the material (SPEC 5.1): the packing law of every scene, and the main
// stage's law of plain linear scenes.
LinearLaw ball_contact_law(const Scene& scene);
// The main stage's ball-ball law (SPEC 5): model, bonds and film factor of the scene.
BallLaw scene_ball_law(const Scene& scene);
std::vector<WallState> scene_walls(const Scene& scene);
EngineSettings engine_settings(const Scene& scene, Backend backend);
PackRequest pack_request(const Scene& scene);
// The placed balls of the scene ([[ball]] tables or pack.file) as engine input.
BallInput placed_balls(const Scene& scene);

// The scene translated to the engine once per run (issue 35): the engine's settings (with
// the packing law), the scene's walls and the main stage's ball-ball law. Every way to a
// specimen (packed, placed, read from a file, resumed, clumps) builds its engine from it.
struct EngineSetup {
  EngineSettings settings;
  std::vector<WallState> walls;
  BallLaw main_law;  // scene_ball_law
  std::unique_ptr<Engine> engine(const BallInput& balls) const { return engine(balls, walls); }
  std::unique_ptr<Engine> engine(const BallInput& balls, std::vector<WallState> with) const {
    return std::make_unique<Engine>(settings, balls, std::move(with));
  }
};
EngineSetup engine_setup(const Scene& scene, Backend backend);

}  // namespace dem
