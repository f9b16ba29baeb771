// The main-stage protocols (issue 35): run.protocol selects one from the registry
// (src/protocol/protocol_registry.cpp); the registry, the scene reader's choices and the
// docs' key table name the same protocols; "cycle" holds the boundaries and refuses a scene
// that moves them.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "protocol/protocol_registry.hpp"
#include "scene/load_scene.hpp"
#include "scene/scene_error.hpp"
#include "scene/show_scene.hpp"
#include "support/scene_engine.hpp"

namespace dem {
namespace {

std::string scene_with_protocol(const std::string& name, const std::string& extra = "") {
  return "[run]\nsteps = 10\nprotocol = \"" + name + "\"\n" + extra;
}

std::set<std::string> registry_names() {
  std::set<std::string> names;
  for (const ProtocolEntry& e : protocol_registry()) names.insert(e.name);
  return names;
}

TEST(Protocols, RegistrySceneReaderAndDocsNameTheSameProtocols) {
  ASSERT_GE(protocol_registry().size(), 2u);
  for (const std::string& name : registry_names()) {
    const Scene s = load_scene_text(scene_with_protocol(name), "p.toml");
    EXPECT_EQ(s.run.protocol, name);
    EXPECT_EQ(load_scene_text(show_scene(s), "shown.toml").run.protocol, name);
  }
  try {
    load_scene_text(scene_with_protocol("creep-typo"), "p.toml");
    ADD_FAILURE() << "an unknown protocol was accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.key, "run.protocol");
  }
  // The `protocol` row of the [run] key table: its allowed values, in backticks.
  std::ifstream docs(std::string(DEM_CONFIGS_DIR) + "/../docs/scene-reference.md");
  ASSERT_TRUE(docs) << "docs/scene-reference.md";
  std::string line, row;
  while (std::getline(docs, line))
    if (line.rfind("| `protocol` |", 0) == 0) row = line;
  ASSERT_FALSE(row.empty()) << "no `protocol` row in docs/scene-reference.md";
  std::vector<std::string> cells;
  std::stringstream cols(row);
  for (std::string c; std::getline(cols, c, '|');) cells.push_back(c);
  ASSERT_GT(cells.size(), 5u);
  std::set<std::string> documented;
  const std::string& allowed = cells[5];
  const std::regex value("`([a-z-]+)`");
  for (auto it = std::sregex_iterator(allowed.begin(), allowed.end(), value);
       it != std::sregex_iterator(); ++it)
    documented.insert((*it)[1]);
  EXPECT_EQ(documented, registry_names()) << "docs/scene-reference.md: " << allowed;
}

TEST(Protocols, AnUnknownNameIsRefusedByTheRegistry) {
  Scene s = test::ball_scene(1e-3, 1e6, 1e6);
  s.run.protocol = "sinusoidal";
  auto engine = test::scene_engine(s, {{{0, 0, 0}}, {1e-3}});
  EXPECT_THROW(make_protocol(s, *engine), std::invalid_argument);
}

// Each key that moves a boundary, with "cycle": refused naming it.
TEST(Protocols, CycleRefusesASceneThatMovesABoundary) {
  const std::string wall = "[[wall]]\nname = \"top\"\nradius = 0.01\n";
  const std::pair<std::string, std::string> cases[] = {
      {wall + "velocity = [0.0, 0.0, -0.01]\n", "wall[0].velocity"},
      {wall + "servo_stress = 1e5\n", "wall[0].servo_stress"},
      {wall + "remove_at_step = 5\n", "wall[0].remove_at_step"},
      {"[domain]\nperiodic = [true, true, true]\nlo = [0.0, 0.0, 0.0]\nhi = [0.01, 0.01, 0.01]\n"
       "strain_rate = [0.0, 0.0, -1.0]\n",
       "domain.strain_rate"},
  };
  for (const auto& [extra, key] : cases) {
    try {
      load_scene_text(scene_with_protocol("cycle", extra), "p.toml");
      ADD_FAILURE() << key << " was accepted with protocol cycle";
    } catch (const SceneError& e) {
      EXPECT_EQ(e.key, key);
    }
    EXPECT_NO_THROW(load_scene_text(scene_with_protocol("compress", extra), "p.toml")) << key;
  }
}

// A top platen above a free ball: "compress" moves it at its scene velocity, "cycle" holds
// it even when the engine's platen had a velocity from before the stage.
TEST(Protocols, CompressMovesThePlatenAndCycleHoldsIt) {
  auto top_travel = [](const std::string& protocol, double scene_speed) {
    Scene s = test::ball_scene(1e-3, 1e6, 1e6);
    s.run.protocol = protocol;
    s.run.steps = 200;
    s.walls = {test::platen_settings("top", {0, 0, 5e-3}, {0, 0, -1}, 5e-3, 1e6),
               test::platen_settings("bottom", {0, 0, -5e-3}, {0, 0, 1}, 5e-3, 1e6)};
    s.walls[0].velocity = {0, 0, -scene_speed};
    auto engine = test::scene_engine(s, {{{0, 0, 0}}, {1e-3}});
    engine->walls()[0].velocity = {0, 0, -0.02};  // left over from an earlier stage
    test::StageRecords records;
    const MainStageReport r = test::run_stage(*engine, s, records);
    EXPECT_EQ(r.steps, 200);
    return std::pair{5e-3 - engine->walls()[0].point[2], r.simulated_time};
  };
  const auto [moved, time] = top_travel("compress", 0.01);
  EXPECT_NEAR(moved, 0.01 * time, 1e-12);
  EXPECT_GT(moved, 0);
  EXPECT_EQ(top_travel("cycle", 0.0).first, 0.0);
}

}  // namespace
}  // namespace dem
