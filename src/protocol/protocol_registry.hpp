// The main-stage protocols by their run.protocol name (issue 35). Adding a protocol touches
// its own file, this registry (protocol_registry.cpp) and the scene declaration of
// run.protocol (its choices in src/scene/scene_keys_stage.cpp; the key table of
// docs/scene-reference.md is generated from it, scripts/update_scene_reference.py); the stage
// runner not at all. tests/unit/test_protocols.cpp checks that the registry and the scene's
// choices agree.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "protocol/protocol.hpp"
#include "scene/scene.hpp"

namespace dem {

struct ProtocolEntry {
  std::string name;     // run.protocol
  std::string meaning;  // one line, for `dem show` and the docs
  std::unique_ptr<Protocol> (*make)(const Scene& scene, Engine& engine);
};

const std::vector<ProtocolEntry>& protocol_registry();

// The protocol of scene.run.protocol on `engine` (the scene outlives it). Throws
// std::invalid_argument for a name the registry lacks.
std::unique_ptr<Protocol> make_protocol(const Scene& scene, Engine& engine);

}  // namespace dem
