// Scene printing (`dem show`): the fully resolved scene as a TOML document.
#pragma once

#include <string>

#include "scene/scene.hpp"

namespace dem {

// Every key, defaults included, each line ending in a comment with its unit and meaning,
// e.g. `kn = 20000000.0  # N/m, ball normal stiffness`. The text loads back with
// load_scene_text() to an equal Scene (reals are printed shortest round-trip, always as
// TOML floats). Walls list the keys of their own type only, as the loader expects.
std::string show_scene(const Scene& scene);

}  // namespace dem
