// The `--set key.path=value` overrides (`dem run --set`, load_scene.hpp): applied in order to
// the parsed TOML document before it is read into a Scene. Internal to scene loading.
#pragma once

#include <toml++/toml.h>

#include <string>

#include "scene/scene_error.hpp"

namespace dem::scene_detail {

// Sets `key.path=value` in the parsed document, creating missing tables on the way;
// `name[N]` indexes an array of tables, and N = size appends a new entry.
void apply_override(toml::table& root, const std::string& file, const std::string& text);

// `e` with " in override <override_text>" appended to what it got (unless its key already is
// the whole override text).
SceneError with_override_note(const SceneError& e, const std::string& override_text);

// True if `override_text` sets `key` or a table/array that holds it.
bool overrides_key(const std::string& override_text, const std::string& key);

}  // namespace dem::scene_detail
