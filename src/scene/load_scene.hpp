// Scene loading: TOML text -> overrides applied -> validated Scene (docs/scene-reference.md).
// Every problem throws SceneError naming the file, the key path and what was expected.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "scene/scene.hpp"

namespace dem {

// Source name of the scene compiled into the binary (configs/default.toml).
inline constexpr std::string_view kEmbeddedDefaultSource = "<embedded default>";

// Overrides are `key.path=value` strings (`dem run --set`), e.g. `material.friction=0.3`,
// `wall[1].velocity=[0,0,-0.2]`; the value is read as a TOML value, else as a bare string.
// They are applied in order to the parsed document before validation.
Scene load_scene_text(std::string_view toml, const std::string& source_name,
                      const std::vector<std::string>& overrides = {});

// Reads the file at `path`; Scene::source is set to `path`.
Scene load_scene_file(const std::string& path, const std::vector<std::string>& overrides = {});

// The embedded default scene (default_scene_toml()), source kEmbeddedDefaultSource.
Scene load_default_scene(const std::vector<std::string>& overrides = {});

}  // namespace dem
