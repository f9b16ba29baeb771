// The key tables of docs/scene-reference.md, generated from the scene schema
// (scene_schema.hpp). In the page each table stands between `<!-- keys: ID -->` and
// `<!-- /keys -->` lines; `dem show --keys` prints them, scripts/update_scene_reference.py
// writes them into the page, and a unit test fails when the page and the schema differ.
// Host-only.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace dem {

struct SceneKeyTable {
  std::string id;        // the schema's id: "run", "contact.burgers.<set>", "wall", ...
  std::string markdown;  // the table, one line per key, ending in a newline
};

// Every table of the schema, in the order of the page.
std::vector<SceneKeyTable> scene_key_tables();

// `page` with the body of every marked block replaced by its generated table. Throws
// std::invalid_argument for a block with an unknown id or without its end line, and for a
// table of the schema that has no block in the page.
std::string with_scene_key_tables(std::string_view page);

}  // namespace dem
