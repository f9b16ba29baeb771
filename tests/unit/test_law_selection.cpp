// The scene picks the contact-law policy it needs (SPEC 5; issue "model only what a scene
// requires"): a plain linear scene runs LinearLaw itself, and a law without bonds, Burgers
// or the film factor allocates none of their per-contact arrays.
#include <gtest/gtest.h>

#include "protocol/scene_setup.hpp"
#include "scene/load_scene.hpp"
#include "support/burgers_tables.hpp"

namespace dem {
namespace {

constexpr const char* kLinear = R"(
[run]
steps = 10
[bonds]
normal_strength = 1.0
shear_strength = 1.0
)";

// kLinear plus the tension and shear sets every Burgers model needs.
const std::string kBurgers = std::string(kLinear) + testing::kBurgersTensionAndShear;

BallLaw law_of(const std::string& text, const std::vector<std::string>& overrides) {
  return scene_ball_law(load_scene_text(text, "law.toml", overrides));
}

TEST(LawSelection, EachSceneGetsItsOwnPolicy) {
  EXPECT_TRUE(std::holds_alternative<LinearLaw>(law_of(kLinear, {})));
  EXPECT_TRUE(std::holds_alternative<BondedLinearLaw>(law_of(kLinear, {"bonds.enabled=true"})));
  const std::string modified = "contact.model=\"burgers-modified\"";
  const std::string ec = "contact.burgers.compression_stiffness=6e5";
  EXPECT_TRUE(
      (std::holds_alternative<BurgersLaw<true, false, false>>(law_of(kBurgers, {modified, ec}))));
  EXPECT_TRUE((std::holds_alternative<BurgersLaw<true, false, true>>(
      law_of(kBurgers, {modified, ec, "bonds.enabled=true"}))));
  EXPECT_TRUE((std::holds_alternative<BurgersLaw<true, true, true>>(
      law_of(kBurgers, {modified, ec, "bonds.enabled=true", "contact.film.enabled=true"}))));
  const std::string burgers = "contact.model=\"burgers\"";
  const std::string comp = "contact.burgers.compression={km=1e6,cm=1e7,kk=1e6,ck=5e6}";
  EXPECT_TRUE(
      (std::holds_alternative<BurgersLaw<false, false, false>>(law_of(kBurgers, {burgers, comp}))));
  EXPECT_TRUE((std::holds_alternative<BurgersLaw<false, true, true>>(
      law_of(kBurgers, {burgers, comp, "bonds.enabled=true", "contact.film.enabled=true"}))));
}

TEST(LawSelection, UnusedFeaturesAllocateNothing) {
  const auto plain = BurgersLaw<true, false, false>::allocate(100);
  EXPECT_EQ(plain.b.state.extent(0), 0u);
  EXPECT_EQ(plain.b.phi_n.extent(0), 0u);
  EXPECT_EQ(plain.n.film.half_thickness.extent(0), 0u);
  EXPECT_EQ(plain.n.f.extent(0), 100u);
  const auto bonded = BurgersLaw<true, false, true>::allocate(100);
  EXPECT_EQ(bonded.b.state.extent(0), 100u);
  EXPECT_EQ(bonded.b.phi_n.extent(0), 100u);
  EXPECT_EQ(bonded.n.film.aspect_ratio.extent(0), 0u);
  // Fixed bond strengths are the law's, not stored per pair.
  const auto fixed = BurgersLaw<true, false, true>::allocate(100, false);
  EXPECT_EQ(fixed.b.state.extent(0), 100u);
  EXPECT_EQ(fixed.b.phi_n.extent(0), 0u);
  EXPECT_EQ(fixed.b.phi_s.extent(0), 0u);
  const auto film = BurgersLaw<true, true, true>::allocate(100);
  EXPECT_EQ(film.n.film.aspect_ratio.extent(0), 100u);
  // The bonded linear law keeps the linear shear force and no Burgers state.
  const auto linear = BondedLinearLaw::allocate(100);
  EXPECT_EQ(linear.s.f.extent(0), 100u);
  EXPECT_EQ(linear.b.state.extent(0), 100u);
}

}  // namespace
}  // namespace dem
