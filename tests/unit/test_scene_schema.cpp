// The scene schema (src/scene/scene_schema.hpp, issue 35 item 4): the key tables of
// docs/scene-reference.md are the schema's, the loader reads what the schema declares and
// refuses the rest, and `dem show` prints the keys of the schema that apply.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include "scene/load_scene.hpp"
#include "scene/scene_error.hpp"
#include "scene/scene_reference.hpp"
#include "scene/scene_schema.hpp"
#include "scene/show_scene.hpp"

namespace dem {
namespace {

std::string reference_page() {
  std::ifstream in(std::string(DEM_CONFIGS_DIR) + "/../docs/scene-reference.md");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The body of the `id` block of a page ("" when it has none).
std::string block(const std::string& page, const std::string& id) {
  const std::string open = "<!-- keys: " + id + " -->\n";
  const std::size_t at = page.find(open);
  if (at == std::string::npos) return "";
  const std::size_t body = at + open.size();
  return page.substr(body, page.find("<!-- /keys -->", body) - body);
}

TEST(SceneReference, PageHoldsTheKeyTablesOfTheSchema) {
  const std::string page = reference_page();
  ASSERT_FALSE(page.empty()) << "docs/scene-reference.md";
  for (const SceneKeyTable& t : scene_key_tables())
    EXPECT_EQ(block(page, t.id), t.markdown)
        << "docs/scene-reference.md, the keys block \"" << t.id
        << "\" differs from the schema: scripts/update_scene_reference.py build/openmp/bin/dem";
  EXPECT_EQ(with_scene_key_tables(page), page);
}

TEST(SceneReference, BlocksThatNameNoTableOrLackOneAreErrors) {
  const std::string page = reference_page();
  EXPECT_THROW(with_scene_key_tables(page + "<!-- keys: runn -->\n<!-- /keys -->\n"),
               std::invalid_argument);
  EXPECT_THROW(with_scene_key_tables(page + "<!-- keys: run -->\n| no end\n"),
               std::invalid_argument);
  const std::string without_run = page.substr(0, page.find("<!-- keys: run -->")) +
                                  page.substr(page.find("<!-- keys: material -->"));
  EXPECT_THROW(with_scene_key_tables(without_run), std::invalid_argument);
}

TEST(SceneReference, RowsCarryTheDeclaredRangeUnitAndDefault) {
  const std::string run = block(reference_page(), "run");
  EXPECT_NE(run.find("| `gauge_thickness` | real | - | `0.8` | (0, 1] | 8 |"), std::string::npos)
      << run;
  EXPECT_NE(run.find("| `history_every` | integer | steps | `100` | >= 1 | 8 |"), std::string::npos)
      << run;
  const std::string wall = block(reference_page(), "wall");
  EXPECT_NE(wall.find("| `kn` | real | N/m | `2e8` | not `hertz-mindlin` | > 0 | 6 |"),
            std::string::npos)
      << wall;
}

// Each declared key of a table is read (a wrong type is refused, naming it) and a key the
// schema does not declare is refused with the list of the declared ones.
TEST(SceneSchema, TheLoaderReadsTheDeclaredKeysAndRefusesOthers) {
  for (const auto& key : scene_schema::timestep_schema().keys) {
    try {
      load_scene_text("[run]\nsteps = 1\n[timestep]\n" + std::string(key.name) + " = \"x\"\n",
                      "t.toml");
      ADD_FAILURE() << "timestep." << key.name << " took a string";
    } catch (const SceneError& e) {
      EXPECT_EQ(e.key, std::string("timestep.") + key.name);
    }
  }
  try {
    load_scene_text("[run]\nsteps = 1\n[timestep]\nsafty = 0.5\n", "t.toml");
    ADD_FAILURE() << "an undeclared key was accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.key, "timestep.safty");
    for (const auto& key : scene_schema::timestep_schema().keys)
      EXPECT_NE(std::string(e.what()).find(key.name), std::string::npos) << e.what();
  }
}

// `dem show` prints one line per key of the schema that applies: the [run] and [timestep]
// tables of the embedded default scene show every key they declare, in order.
TEST(SceneSchema, ShowPrintsTheDeclaredKeysInOrder) {
  const std::string shown = show_scene(load_default_scene());
  std::size_t at = shown.find("\n[timestep]\n");
  ASSERT_NE(at, std::string::npos);
  for (const auto& key : scene_schema::timestep_schema().keys) {
    const std::size_t next = shown.find("\n" + std::string(key.name) + " = ", at);
    EXPECT_NE(next, std::string::npos) << key.name;
    at = next;
  }
  at = shown.find("\n[run]\n");
  for (const auto& key : scene_schema::run_schema().keys) {
    const std::size_t next = shown.find("\n" + std::string(key.name) + " = ", at);
    EXPECT_NE(next, std::string::npos) << key.name;
    at = next;
  }
}

// A key declared for one wall type is refused on the other, by the loader's context.
TEST(SceneSchema, AKeyOfTheOtherWallTypeIsRefused) {
  const std::string base = "[run]\nsteps = 1\n[[wall]]\nname = \"w\"\nradius = 0.01\n";
  EXPECT_NO_THROW(load_scene_text(base + "type = \"cylinder\"\nheight = 0.02\n", "w.toml"));
  try {
    load_scene_text(base + "type = \"platen\"\nheight = 0.02\n", "w.toml");
    ADD_FAILURE() << "a platen took height";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.key, "wall[0].height");
  }
}

// Names are unique within a table and context, so each key is read once.
TEST(SceneSchema, KeyNamesAreUniquePerContext) {
  std::set<std::string> seen;
  for (const auto& key : scene_schema::wall_schema().keys) {
    const bool platen = scene_schema::applies(key.applies, {.platen = true});
    const bool cylinder = scene_schema::applies(key.applies, {.platen = false});
    if (platen) {
      EXPECT_TRUE(seen.insert(std::string("p.") + key.name).second) << key.name;
    }
    if (cylinder) {
      EXPECT_TRUE(seen.insert(std::string("c.") + key.name).second) << key.name;
    }
  }
  for (const SceneKeyTable& t : scene_key_tables()) EXPECT_FALSE(t.markdown.empty()) << t.id;
}

}  // namespace
}  // namespace dem
