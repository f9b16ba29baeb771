// Hands the packed specimen to the scene's contact model (SPEC 5) before the main stage:
// the model's law replaces the packing law, then the bonds are made (SPEC 5.3: "bond all
// current contacts") and a seeded fraction of them removed.
#pragma once

#include <string>

#include "engine/engine.hpp"
#include "scene/scene.hpp"

namespace dem {

struct ContactStageReport {
  std::string model;  // contact.model
  bool film = false;
  int bonds_made = 0;
  int bonds_removed = 0;
};

// `law`: the main stage's ball-ball law (scene_ball_law, EngineSetup::main_law).
ContactStageReport install_contact_model(Engine& engine, const Scene& scene, const BallLaw& law);

}  // namespace dem
