// End-to-end tests of scene errors: `dem run` and `dem check` on broken scene files and bad
// `--set` overrides exit with status 2, name the file, the key path and what was expected,
// and never create the output directory.
#include <gtest/gtest.h>

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "e2e/e2e_common.hpp"

namespace dem::e2e {
namespace {

struct BadScene {
  const char* tag;       // test name suffix and file name
  const char* from;      // text of the smoke scene to replace
  const char* to;        // the broken replacement
  const char* key_path;  // what the message must name ("" for a syntax error)
};

void PrintTo(const BadScene& c, std::ostream* os) { *os << c.tag; }

// Each case edits configs/smoke/compress_small.toml in one place.
const BadScene kBadScenes[] = {
    {"UnknownKey", "[motion]\n", "[motion]\nlocal_dampin = 0.5\n", "motion.local_dampin"},
    {"WrongType", "steps = 600 ", "steps = \"600\" ", "run.steps"},
    {"RealForInteger", "history_every = 50 ", "history_every = 50.0 ", "run.history_every"},
    {"NegativeStiffness", "kn = 2.0e7 ", "kn = -2.0e7 ", "material.kn"},
    {"PorosityAboveOne", "porosity = 0.36", "porosity = 1.5", "pack.porosity"},
    {"NegativeFriction", "friction = 0.5 ", "friction = -0.1 ", "material.friction"},
    {"ZeroWallStiffness", "kn = 2.0e8                 # N/m\nvelocity", "kn = 0.0\nvelocity",
     "wall[1].kn"},
    {"VectorOfTwo", "velocity = [0.0, 0.0, -0.1]", "velocity = [0.0, -0.1]", "wall[1].velocity"},
    {"SyntaxError", "[motion]\n", "[motion\n", ""},
};

class BadSceneTest : public ::testing::TestWithParam<BadScene> {
 protected:
  void SetUp() override {
    dir_ = test_dir();
    const BadScene& c = GetParam();
    const std::string text = replace_once(read_text_file(compress_smoke()), c.from, c.to);
    scene_ = (dir_ / (std::string(c.tag) + ".toml")).string();
    write_text_file(scene_, text);
  }

  void expect_scene_error(const DemResult& r) const {
    const BadScene& c = GetParam();
    EXPECT_EQ(r.status, 2) << r.describe();
    EXPECT_NE(r.err.find(scene_), std::string::npos) << "stderr does not name the file\n"
                                                     << r.describe();
    EXPECT_NE(r.err.find("expected"), std::string::npos) << r.describe();
    if (*c.key_path) {
      EXPECT_NE(r.err.find(std::string(": ") + c.key_path + ": "), std::string::npos)
          << "stderr does not name the key " << c.key_path << "\n"
          << r.describe();
    } else {
      // A syntax error names the line and column instead: FILE:LINE:COL.
      EXPECT_NE(r.err.find(scene_ + ":"), std::string::npos) << r.describe();
      EXPECT_NE(r.err.find("TOML"), std::string::npos) << r.describe();
    }
  }

  fs::path dir_;
  std::string scene_;
};

TEST_P(BadSceneTest, RunExitsTwoAndCreatesNoOutput) {
  const fs::path out = dir_ / "out";
  const DemResult r = run_dem({"run", scene_, "--out", out.string()});
  expect_scene_error(r);
  EXPECT_FALSE(fs::exists(out)) << "the output directory exists after a scene error";
}

TEST_P(BadSceneTest, CheckExitsTwo) {
  const DemResult r = run_dem({"check", scene_});
  expect_scene_error(r);
  EXPECT_EQ(r.out.find(": ok"), std::string::npos) << r.describe();
}

TEST_P(BadSceneTest, ShowExitsTwo) {
  const DemResult r = run_dem({"show", scene_});
  expect_scene_error(r);
}

INSTANTIATE_TEST_SUITE_P(E2E, BadSceneTest, ::testing::ValuesIn(kBadScenes),
                         [](const auto& info) { return std::string(info.param.tag); });

struct BadOverride {
  const char* tag;
  const char* set;       // the --set argument
  const char* key_path;  // what the message must name
};

void PrintTo(const BadOverride& c, std::ostream* os) { *os << c.tag; }

const BadOverride kBadOverrides[] = {
    {"NegativeKn", "material.kn=-1", "material.kn"},
    {"UnknownTable", "nosuchtable.x=1", "nosuchtable"},
    {"UnknownKey", "material.nosuchkey=1", "material.nosuchkey"},
    {"WrongType", "run.steps=1.5", "run.steps"},
    {"NoEquals", "material.friction", "material.friction"},
    {"WallIndexTooLarge", "wall[7].kn=1", "wall[7]"},
    {"NegativeFriction", "material.friction=-0.1", "material.friction"},
};

class BadOverrideTest : public ::testing::TestWithParam<BadOverride> {};

TEST_P(BadOverrideTest, RunAndCheckExitTwo) {
  const BadOverride& c = GetParam();
  const fs::path out = test_dir() / "out";
  const DemResult run = run_dem({"run", compress_smoke(), "--set", c.set, "--out", out.string()});
  EXPECT_EQ(run.status, 2) << run.describe();
  EXPECT_NE(run.err.find(c.key_path), std::string::npos) << run.describe();
  EXPECT_NE(run.err.find("expected"), std::string::npos) << run.describe();
  EXPECT_FALSE(fs::exists(out)) << "the output directory exists after a bad override";

  const DemResult check = run_dem({"check", compress_smoke(), "--set", c.set});
  EXPECT_EQ(check.status, 2) << check.describe();
  EXPECT_NE(check.err.find(c.key_path), std::string::npos) << check.describe();
}

INSTANTIATE_TEST_SUITE_P(E2E, BadOverrideTest, ::testing::ValuesIn(kBadOverrides),
                         [](const auto& info) { return std::string(info.param.tag); });

// The embedded default scene takes overrides too, and rejects bad ones the same way.
TEST(BadOverride, OnTheEmbeddedSceneExitsTwo) {
  const fs::path out = test_dir() / "out";
  const DemResult r = run_dem({"run", "--set", "material.kn=-1", "--out", out.string()});
  EXPECT_EQ(r.status, 2) << r.describe();
  EXPECT_NE(r.err.find("<embedded default>"), std::string::npos) << r.describe();
  EXPECT_NE(r.err.find("material.kn"), std::string::npos) << r.describe();
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace dem::e2e
