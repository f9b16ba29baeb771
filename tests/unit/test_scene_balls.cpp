// Scene loading of placed balls ([[ball]], docs/ball-files.md) and of the Hertz-Mindlin
// material keys (docs/contact-hertz-mindlin.md): values read as written, `dem show` output
// reloads to the same scene, and keys of the other model are refused with their name.
#include <gtest/gtest.h>

#include <string>

#include "scene/load_scene.hpp"
#include "scene/scene_error.hpp"
#include "scene/show_scene.hpp"

namespace dem {
namespace {

const char* kHertzBalls = R"(
[run]
steps = 10
[contact]
model = "hertz-mindlin"
[material]
density = 2800.0
youngs_modulus = 4.8e10
poisson_ratio = 0.2
restitution = 0.9
[[wall]]
name = "bottom"
radius = 0.1
youngs_modulus = 7.0e10
[[ball]]
position = [0.0, 0.0, 0.0101]
radius = 0.01
velocity = [0.0, 0.0, -10.0]
spin = [1.0, 2.0, 3.0]
[[ball]]
position = [0.0, 0.05, 0.0101]
fixed = true
)";

std::string error_of(const std::string& toml) {
  try {
    load_scene_text(toml, "t.toml");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "no error";
}

TEST(SceneBalls, BallTablesAndHertzKeysLoadAsWritten) {
  const Scene s = load_scene_text(kHertzBalls, "t.toml");
  ASSERT_EQ(s.balls.size(), 2u);
  EXPECT_EQ(s.balls[0].position, (Vec3d{0.0, 0.0, 0.0101}));
  EXPECT_EQ(s.balls[0].velocity, (Vec3d{0.0, 0.0, -10.0}));
  EXPECT_EQ(s.balls[0].spin, (Vec3d{1.0, 2.0, 3.0}));
  EXPECT_FALSE(s.balls[0].fixed);
  EXPECT_EQ(s.balls[1].radius, s.material.radius);  // unset: material.radius
  EXPECT_TRUE(s.balls[1].fixed);
  EXPECT_EQ(s.material.youngs_modulus, 4.8e10);
  EXPECT_EQ(s.material.restitution, 0.9);
  EXPECT_EQ(s.walls[0].youngs_modulus, 7.0e10);
  EXPECT_FALSE(s.walls[0].poisson_ratio.has_value());  // the balls' nu
}

TEST(SceneBalls, ShowReloadsToTheSameText) {
  const Scene a = load_scene_text(kHertzBalls, "t.toml");
  const std::string text = show_scene(a);
  EXPECT_NE(text.find("[[ball]]"), std::string::npos) << text;
  EXPECT_EQ(text.find("kn ="), std::string::npos) << text;  // no linear keys for Hertz
  Scene b = load_scene_text(text, "t.toml");
  EXPECT_EQ(show_scene(b), text);
  ASSERT_EQ(b.balls.size(), 2u);
  EXPECT_EQ(b.balls[0].spin, a.balls[0].spin);
  EXPECT_EQ(b.balls[1].fixed, true);
}

TEST(SceneBalls, KeysOfTheOtherModelAreRefused) {
  std::string t = kHertzBalls;
  EXPECT_NE(error_of(t + "").find("no error"), std::string::npos);
  const std::string with_kn =
      std::string(kHertzBalls)
          .replace(std::string(kHertzBalls).find("restitution"), 0, "kn = 1.0\n");
  EXPECT_NE(error_of(with_kn).find("material.kn"), std::string::npos) << error_of(with_kn);
  const std::string linear_with_e =
      "[run]\nsteps = 1\n[material]\nyoungs_modulus = 1.0e9\n[[ball]]\nposition = [0.0, 0.0, "
      "0.0]\n";
  EXPECT_NE(error_of(linear_with_e).find("material.youngs_modulus"), std::string::npos)
      << error_of(linear_with_e);
  const std::string no_e =
      "[run]\nsteps = 1\n[contact]\nmodel = \"hertz-mindlin\"\n"
      "[[ball]]\nposition = [0.0, 0.0, 0.0]\n";
  EXPECT_NE(error_of(no_e).find("t.toml: material.youngs_modulus: expected a number > 0 (Pa)"),
            std::string::npos)
      << error_of(no_e);
  // Packing uses the linear law: a packed Hertz-Mindlin scene is refused.
  const std::string packed =
      "[run]\nsteps = 1\n[contact]\nmodel = \"hertz-mindlin\"\n"
      "[material]\nyoungs_modulus = 1.0e9\n";
  EXPECT_NE(error_of(packed).find("t.toml: contact.model: expected \"hertz-mindlin\" with placed "
                                  "balls only"),
            std::string::npos)
      << error_of(packed);
  const std::string nu =
      std::string(kHertzBalls)
          .replace(std::string(kHertzBalls).find("poisson_ratio = 0.2"), 19, "poisson_ratio = 0.5");
  EXPECT_NE(error_of(nu).find("material.poisson_ratio"), std::string::npos) << error_of(nu);
}

TEST(SceneBalls, PreparationOfPlacedBallsIsRefused) {
  const std::string t = std::string(kHertzBalls) + "[prepare]\nenabled = true\n";
  EXPECT_NE(error_of(t).find("t.toml: prepare.enabled: expected false with placed balls"),
            std::string::npos)
      << error_of(t);
}

}  // namespace
}  // namespace dem
