// `extends = "base.toml"` (docs/scene-reference.md, "Scenes built on other scenes"): a scene
// file names another scene file, relative to its own folder, and states only what differs.
// Internal to scene loading (load_scene.cpp).
#pragma once

#include <toml++/toml.h>

#include <filesystem>
#include <string>
#include <string_view>

namespace dem::scene_detail {

// The text of scene file `path`; a file that cannot be opened or read (permissions, a
// directory, an I/O error) is a SceneError naming `file` and `key` (the referring scene and
// "extends" for a base; `path` and "" for a top-level scene), never an empty scene.
std::string read_scene_text(const std::filesystem::path& path, const std::string& file,
                            const std::string& key);

// The TOML document of a scene; a syntax error is a SceneError with line and column.
toml::table parse_document(std::string_view text, const std::string& source);

// Replaces `root` (parsed from `file`) by its base chain merged with it, when it has an
// `extends` key, and removes the key. Merge rules: tables merge key by key; a `[[wall]]`
// entry merges into the base's wall of the same `name` (other entries are appended); every
// other value, arrays included, replaces the base's. Chains are followed (at most 16 deep);
// a cycle, a missing base or a base that is not valid TOML is a SceneError naming `file`.
void resolve_extends(toml::table& root, const std::filesystem::path& file);

// SceneError when a scene that is not a file (the embedded default) uses `extends`.
void reject_extends(const toml::table& root, const std::string& source);

}  // namespace dem::scene_detail
