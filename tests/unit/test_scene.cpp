// Scene loading, validation, overrides and printing (src/scene/, docs/scene-reference.md).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "scene/default_scene.hpp"
#include "scene/load_scene.hpp"
#include "scene/scene_error.hpp"
#include "scene/show_scene.hpp"
#include "support/burgers_tables.hpp"

namespace dem {
namespace {

// A small valid scene: one platen, a stop criterion; tests edit it with overrides.
constexpr const char* kMinimal = R"(
[run]
steps = 10

[[wall]]
name = "bottom"
radius = 0.01

[[wall]]
name = "lateral"
type = "cylinder"
radius = 0.01
)";

void expect_vec_eq(const Vec3d& a, const Vec3d& b, const char* what) {
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(a[i], b[i]) << what << "[" << i << "]";
}

// Field-by-field comparison (Scene has no operator==): every field of scene.hpp is listed,
// so a field that show_scene or load_scene forgets makes the round trip tests fail.
void expect_same_scene(const Scene& a, const Scene& b) {
  EXPECT_EQ(a.run.name, b.run.name);
  EXPECT_EQ(a.run.protocol, b.run.protocol);
  EXPECT_EQ(a.run.steps, b.run.steps);
  EXPECT_DOUBLE_EQ(a.run.time, b.run.time);
  EXPECT_DOUBLE_EQ(a.run.max_axial_strain, b.run.max_axial_strain);
  EXPECT_DOUBLE_EQ(a.run.max_distortional_strain, b.run.max_distortional_strain);
  EXPECT_EQ(a.run.history_every, b.run.history_every);
  EXPECT_EQ(a.run.snapshot_every, b.run.snapshot_every);
  EXPECT_DOUBLE_EQ(a.run.max_kinetic_growth, b.run.max_kinetic_growth);
  EXPECT_EQ(a.run.guard, b.run.guard);
  EXPECT_EQ(a.run.precision.empty() ? "double" : a.run.precision,
            b.run.precision.empty() ? "double" : b.run.precision);
  EXPECT_DOUBLE_EQ(a.run.max_overlap, b.run.max_overlap);
  EXPECT_DOUBLE_EQ(a.run.max_burgers_step, b.run.max_burgers_step);
  EXPECT_EQ(a.run.servo_every, b.run.servo_every);
  EXPECT_DOUBLE_EQ(a.run.gauge_thickness, b.run.gauge_thickness);
  EXPECT_DOUBLE_EQ(a.run.max_strain_rate, b.run.max_strain_rate);
  EXPECT_DOUBLE_EQ(a.run.failure_rate_ratio, b.run.failure_rate_ratio);
  EXPECT_DOUBLE_EQ(a.run.deviator_stress, b.run.deviator_stress);
  EXPECT_DOUBLE_EQ(a.run.stress_ratio, b.run.stress_ratio);
  EXPECT_EQ(a.run.backend, b.run.backend);
  EXPECT_EQ(a.run.seed, b.run.seed);

  EXPECT_DOUBLE_EQ(a.material.radius, b.material.radius);
  EXPECT_DOUBLE_EQ(a.material.radius_spread, b.material.radius_spread);
  EXPECT_DOUBLE_EQ(a.material.density, b.material.density);
  EXPECT_DOUBLE_EQ(a.material.density_scale, b.material.density_scale);
  EXPECT_DOUBLE_EQ(a.material.kn, b.material.kn);
  EXPECT_EQ(a.material.kt, b.material.kt);
  EXPECT_DOUBLE_EQ(a.material.ks, b.material.ks);
  EXPECT_DOUBLE_EQ(a.material.friction, b.material.friction);

  EXPECT_EQ(a.contact.model, b.contact.model);
  EXPECT_EQ(a.contact.stiffness, b.contact.stiffness);
  EXPECT_DOUBLE_EQ(a.contact.normal_damping, b.contact.normal_damping);
  EXPECT_DOUBLE_EQ(a.contact.shear_damping, b.contact.shear_damping);
  auto same_set = [](const BurgersSet& x, const BurgersSet& y, const char* what) {
    EXPECT_EQ(x.given, y.given) << what;
    EXPECT_DOUBLE_EQ(x.km, y.km) << what;
    EXPECT_DOUBLE_EQ(x.cm, y.cm) << what;
    EXPECT_DOUBLE_EQ(x.kk, y.kk) << what;
    EXPECT_DOUBLE_EQ(x.ck, y.ck) << what;
  };
  same_set(a.contact.burgers.compression, b.contact.burgers.compression, "compression");
  same_set(a.contact.burgers.tension, b.contact.burgers.tension, "tension");
  same_set(a.contact.burgers.shear, b.contact.burgers.shear, "shear");
  EXPECT_DOUBLE_EQ(a.contact.burgers.compression_stiffness,
                   b.contact.burgers.compression_stiffness);
  EXPECT_EQ(a.contact.film.enabled, b.contact.film.enabled);
  EXPECT_DOUBLE_EQ(a.contact.film.half_thickness, b.contact.film.half_thickness);
  EXPECT_DOUBLE_EQ(a.contact.film.aspect_ratio, b.contact.film.aspect_ratio);
  EXPECT_DOUBLE_EQ(a.contact.film.a0, b.contact.film.a0);
  EXPECT_DOUBLE_EQ(a.contact.film.creep_exponent, b.contact.film.creep_exponent);

  EXPECT_EQ(a.bonds.enabled, b.bonds.enabled);
  EXPECT_DOUBLE_EQ(a.bonds.normal_strength, b.bonds.normal_strength);
  EXPECT_DOUBLE_EQ(a.bonds.shear_strength, b.bonds.shear_strength);
  EXPECT_DOUBLE_EQ(a.bonds.grain_normal_strength, b.bonds.grain_normal_strength);
  EXPECT_DOUBLE_EQ(a.bonds.grain_shear_strength, b.bonds.grain_shear_strength);
  EXPECT_DOUBLE_EQ(a.bonds.normal_strength_sd, b.bonds.normal_strength_sd);
  EXPECT_DOUBLE_EQ(a.bonds.shear_strength_sd, b.bonds.shear_strength_sd);
  EXPECT_EQ(a.bonds.seed, b.bonds.seed);
  EXPECT_EQ(a.bonds.bond_new_contacts, b.bonds.bond_new_contacts);
  EXPECT_DOUBLE_EQ(a.bonds.remove_fraction, b.bonds.remove_fraction);
  EXPECT_EQ(a.bonds.removed_friction, b.bonds.removed_friction);

  expect_vec_eq(a.motion.gravity, b.motion.gravity, "motion.gravity");
  EXPECT_DOUBLE_EQ(a.motion.local_damping, b.motion.local_damping);

  EXPECT_DOUBLE_EQ(a.timestep.safety, b.timestep.safety);
  EXPECT_DOUBLE_EQ(a.timestep.fixed, b.timestep.fixed);
  EXPECT_EQ(a.timestep.update_every, b.timestep.update_every);

  EXPECT_DOUBLE_EQ(a.neighbour.skin, b.neighbour.skin);

  EXPECT_EQ(a.domain.periodic, b.domain.periodic);
  expect_vec_eq(a.domain.lo, b.domain.lo, "domain.lo");
  expect_vec_eq(a.domain.hi, b.domain.hi, "domain.hi");
  expect_vec_eq(a.domain.strain_rate, b.domain.strain_rate, "domain.strain_rate");

  EXPECT_EQ(a.pack.region, b.pack.region);
  EXPECT_DOUBLE_EQ(a.pack.porosity, b.pack.porosity);
  EXPECT_EQ(a.pack.count, b.pack.count);
  EXPECT_DOUBLE_EQ(a.pack.height, b.pack.height);
  EXPECT_DOUBLE_EQ(a.pack.diameter, b.pack.diameter);
  EXPECT_DOUBLE_EQ(a.pack.initial_radius_fraction, b.pack.initial_radius_fraction);
  EXPECT_EQ(a.pack.grow_steps, b.pack.grow_steps);
  EXPECT_EQ(a.pack.settle_steps, b.pack.settle_steps);
  EXPECT_DOUBLE_EQ(a.pack.local_damping, b.pack.local_damping);
  EXPECT_EQ(a.pack.tile, b.pack.tile);

  EXPECT_EQ(a.prepare.enabled, b.prepare.enabled);
  EXPECT_DOUBLE_EQ(a.prepare.target_stress, b.prepare.target_stress);
  EXPECT_DOUBLE_EQ(a.prepare.equilibrium_ratio, b.prepare.equilibrium_ratio);
  EXPECT_EQ(a.prepare.check_every, b.prepare.check_every);
  EXPECT_EQ(a.prepare.max_settle_steps, b.prepare.max_settle_steps);
  EXPECT_EQ(a.prepare.max_reductions, b.prepare.max_reductions);
  EXPECT_EQ(a.prepare.min_contacts, b.prepare.min_contacts);
  EXPECT_DOUBLE_EQ(a.prepare.enlarge_factor, b.prepare.enlarge_factor);
  EXPECT_EQ(a.prepare.max_enlarge_rounds, b.prepare.max_enlarge_rounds);
  EXPECT_DOUBLE_EQ(a.prepare.max_loose_fraction, b.prepare.max_loose_fraction);
  EXPECT_EQ(a.clumps.enabled, b.clumps.enabled);
  EXPECT_DOUBLE_EQ(a.clumps.size_ratio, b.clumps.size_ratio);
  EXPECT_DOUBLE_EQ(a.clumps.volume_factor, b.clumps.volume_factor);
  EXPECT_EQ(a.clumps.seed, b.clumps.seed);
  EXPECT_DOUBLE_EQ(a.clumps.compaction_stress, b.clumps.compaction_stress);
  EXPECT_DOUBLE_EQ(a.clumps.release_stress, b.clumps.release_stress);
  EXPECT_EQ(a.clumps.release_stages, b.clumps.release_stages);
  EXPECT_EQ(a.clumps.max_stage_steps, b.clumps.max_stage_steps);
  EXPECT_DOUBLE_EQ(a.clumps.height_to_diameter, b.clumps.height_to_diameter);
  EXPECT_EQ(a.clumps.top_wall, b.clumps.top_wall);
  EXPECT_EQ(a.prepare.finish, b.prepare.finish);
  EXPECT_EQ(a.prepare.lateral_wall, b.prepare.lateral_wall);
  EXPECT_DOUBLE_EQ(a.prepare.confining_stress, b.prepare.confining_stress);

  ASSERT_EQ(a.walls.size(), b.walls.size());
  for (std::size_t i = 0; i < a.walls.size(); ++i) {
    const WallSettings& x = a.walls[i];
    const WallSettings& y = b.walls[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.type, y.type);
    expect_vec_eq(x.point, y.point, "wall.point");
    expect_vec_eq(x.normal, y.normal, "wall.normal");
    EXPECT_DOUBLE_EQ(x.radius, y.radius);
    EXPECT_DOUBLE_EQ(x.height, y.height);
    EXPECT_DOUBLE_EQ(x.kn, y.kn);
    EXPECT_DOUBLE_EQ(x.ks, y.ks);
    EXPECT_DOUBLE_EQ(x.friction, y.friction);
    expect_vec_eq(x.velocity, y.velocity, "wall.velocity");
    EXPECT_DOUBLE_EQ(x.radial_velocity, y.radial_velocity);
    EXPECT_EQ(x.remove_at_step, y.remove_at_step);
    EXPECT_EQ(x.servo_stress, y.servo_stress);
    EXPECT_DOUBLE_EQ(x.servo_relaxation, y.servo_relaxation);
    EXPECT_DOUBLE_EQ(x.servo_max_speed, y.servo_max_speed);
  }
}

// Loading must throw a SceneError naming `key` and saying what was expected.
void expect_scene_error(const std::string& toml, const std::string& key,
                        const std::vector<std::string>& overrides = {}) {
  try {
    load_scene_text(toml, "test.toml", overrides);
    ADD_FAILURE() << "no SceneError for key " << key;
  } catch (const SceneError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.key, key) << what;
    EXPECT_NE(what.find(key), std::string::npos) << what;
    EXPECT_NE(what.find("expected"), std::string::npos) << what;
    EXPECT_EQ(what.rfind("test.toml: ", 0), 0u) << what;
  }
}

TEST(Scene, EmbeddedDefaultLoads) {
  const Scene s = load_default_scene();
  EXPECT_EQ(s.source, "<embedded default>");
  EXPECT_EQ(s.run.name, "default-v11");
  EXPECT_EQ(s.contact.model, "burgers-modified");
  EXPECT_TRUE(s.contact.film.enabled);
  EXPECT_TRUE(s.prepare.enabled);
  EXPECT_DOUBLE_EQ(s.material.kn, 1.4e6);
  EXPECT_DOUBLE_EQ(s.material.radius_spread, 0.0);  // not in the file: the default
  ASSERT_EQ(s.walls.size(), 3u);
  EXPECT_EQ(s.walls[1].name, "top");
  EXPECT_EQ(s.walls[1].servo_stress, 4.0e5);
  EXPECT_EQ(s.walls[2].type, "cylinder");
  EXPECT_DOUBLE_EQ(s.walls[2].height, 29.2e-3);
}

TEST(Scene, FileSetsSourceAndMissingFileIsAnError) {
  const auto path = std::filesystem::temp_directory_path() / "dem_test_scene.toml";
  {
    std::ofstream out(path);
    out << kMinimal;
  }
  const Scene s = load_scene_file(path.string());
  EXPECT_EQ(s.source, path.string());
  std::filesystem::remove(path);
  EXPECT_THROW(load_scene_file(path.string()), SceneError);
}

// A scene folder in the temp directory, removed at the end of the test.
struct SceneFolder {
  std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("dem_test_extends_" +
       std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
  SceneFolder() { std::filesystem::create_directories(dir / "sub"); }
  ~SceneFolder() { std::filesystem::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  }
};

TEST(SceneExtends, MergesTablesAndWallsByName) {
  SceneFolder f;
  f.write("base.toml", std::string(kMinimal) + "[material]\nfriction = 0.3\nradius = 1e-3\n");
  const std::string derived = f.write("sub/derived.toml", R"(
extends = "../base.toml"
[material]
friction = 0.7
[[wall]]
name = "lateral"
radius = 0.02
[[wall]]
name = "top"
point = [0.0, 0.0, 0.05]
normal = [0.0, 0.0, -1.0]
radius = 0.01
)");
  const Scene s = load_scene_file(derived);
  EXPECT_EQ(s.run.steps, 10);                  // from the base
  EXPECT_DOUBLE_EQ(s.material.friction, 0.7);  // replaced
  EXPECT_DOUBLE_EQ(s.material.radius, 1e-3);   // kept
  ASSERT_EQ(s.walls.size(), 3u);               // bottom, lateral (merged), top (appended)
  EXPECT_EQ(s.walls[1].name, "lateral");
  EXPECT_DOUBLE_EQ(s.walls[1].radius, 0.02);
  EXPECT_EQ(s.walls[1].type, "cylinder");  // kept from the base entry
  EXPECT_EQ(s.walls[2].name, "top");
  EXPECT_EQ(s.source, derived);
  // Overrides apply after the merge.
  EXPECT_DOUBLE_EQ(load_scene_file(derived, {"material.friction=0.1"}).material.friction, 0.1);
}

TEST(SceneExtends, ChainsAndErrors) {
  SceneFolder f;
  f.write("a.toml", kMinimal);
  f.write("b.toml", "extends = \"a.toml\"\n[run]\nsteps = 20\n");
  EXPECT_EQ(load_scene_file(f.write("c.toml", "extends = \"b.toml\"\n")).run.steps, 20);
  const auto message = [](const std::string& path) {
    try {
      load_scene_file(path);
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(f.write("missing.toml", "extends = \"nope.toml\"\n"))
                .find("extends: expected the path of a scene file"),
            std::string::npos);
  f.write("x.toml", "extends = \"y.toml\"\n");
  EXPECT_NE(message(f.write("y.toml", "extends = \"x.toml\"\n")).find("a cycle"),
            std::string::npos);
  EXPECT_NE(message(f.write("num.toml", "extends = 3\n")).find("extends: expected a string"),
            std::string::npos);
  // A base with a syntax error names the base and the line.
  f.write("broken.toml", "[run\n");
  EXPECT_NE(
      message(f.write("on_broken.toml", "extends = \"broken.toml\"\n")).find("broken.toml:1:"),
      std::string::npos);
  // The embedded default and text scenes have no folder to resolve against.
  EXPECT_THROW(load_scene_text("extends = \"a.toml\"\n", "<text>"), SceneError);
}

#if defined(DEM_CONFIGS_DIR) || defined(DEM_SOURCE_DIR)
// Every shipped scene must load: a config that drifts from the loader fails here, not at run.
TEST(Scene, ShippedConfigsLoad) {
#ifdef DEM_CONFIGS_DIR
  const std::filesystem::path dir = DEM_CONFIGS_DIR;
#else
  const std::filesystem::path dir = std::filesystem::path(DEM_SOURCE_DIR) / "configs";
#endif
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    if (entry.path().extension() != ".toml") continue;
    EXPECT_NO_THROW(load_scene_file(entry.path().string())) << entry.path();
  }
}
#endif

TEST(Scene, ShowLoadRoundTripOfDefault) {
  const Scene a = load_default_scene();
  const std::string text = show_scene(a);
  EXPECT_NE(text.find("kn = 1400000.0"), std::string::npos) << text;  // a float, not an int
  EXPECT_NE(text.find("# N/m, ball normal (compressive) stiffness"), std::string::npos) << text;
  const Scene b = load_scene_text(text, "shown.toml");
  expect_same_scene(a, b);
  EXPECT_EQ(b.source, "shown.toml");
  // Printing is a fixed point once the source line is the same.
  Scene c = b;
  c.source = a.source;
  EXPECT_EQ(show_scene(c), text);
}

TEST(Scene, ShowLoadRoundTripWithEveryFieldChanged) {
  Scene a;
  // run.protocol stays "compress": "cycle" refuses the walls' motion set below (its round
  // trip: tests/unit/test_protocols.cpp).
  a.run = {"all \"fields\"", "compress", 123, 0.25, 0.01, 7, 3, 0.5, 2.0, 50.0, 4, 0.0, 0.0,
           "openmp",         42};
  a.material = {1.1e-3, 0.2, 2700.5, 1e4, 3e7, std::nullopt, 4e6, 0.35};
  a.contact = {"linear", "contact", 0.05, 0.07, {}, {}};
  a.motion = {{0.0, -0.5, -9.81}, 0.3};
  a.timestep = {0.5, 1e-7, 50};
  a.neighbour = {0.2};
  a.domain = {{true, true, true}, {-1e-3, -2e-3, -3e-3}, {1e-2, 2e-2, 3e-2}, {0.0, 1e-3, -2e-3}};
  a.pack = {"box", 0.4, 500, 1e-2, 5e-3, 0.6, 100, 200, 0.55, {2, 3, 4}};
  WallSettings platen;
  platen.name = "plate";
  platen.point = {1e-3, 2e-3, 3e-3};
  platen.normal = {0.6, 0.0, 0.8};
  platen.radius = 4e-3;
  platen.kn = 1e9;
  platen.ks = 1e6;
  platen.friction = 0.1;
  platen.velocity = {0.0, 1e-3, -0.1};
  platen.remove_at_step = 1000;
  WallSettings cylinder;
  cylinder.name = "ring";
  cylinder.type = "cylinder";
  cylinder.radius = 5e-3;
  cylinder.height = 6e-3;
  cylinder.kn = 3e8;
  cylinder.ks = 2e3;
  cylinder.friction = 0.2;
  cylinder.radial_velocity = -1e-4;
  cylinder.remove_at_step = 0;
  cylinder.servo_relaxation = 0.3;
  cylinder.servo_max_speed = 0.02;
  WallSettings servo = cylinder;
  servo.name = "servo-ring";
  servo.radial_velocity = 0;
  servo.servo_stress = 1e5;
  a.walls = {platen, cylinder, servo};
  a.prepare = {true, 50.0, 2e-3, 100, 5000, 10, 5, 1.02, 7, 0.05, "isotropic-servo", "ring", 1e4};
  a.run.snapshot_every = 250;
  a.run.max_kinetic_growth = 30;
  a.run.guard = "warn";
  a.run.precision = "float";
  a.run.max_overlap = 0.1;
  a.run.max_burgers_step = 0.05;
  a.clumps = {true, 0.5, 1.1, 9, 1e7, 500.0, 4, 1234, 1.8, "plate"};
  expect_same_scene(a, load_scene_text(show_scene(a), "shown.toml"));
}

// The bitumen laws' tables (SPEC 5.2-5.5): modified Burgers with film and bonds from grain
// strengths, then the default model and the bonded linear law with its own Kt.
TEST(Scene, ShowLoadRoundTripOfBitumenLaws) {
  Scene a;
  a.run.steps = 10;
  a.contact.model = "burgers-modified";
  a.contact.burgers.compression_stiffness = 0.7e6;
  a.contact.burgers.tension = {0.36e6, 2.4e6, 0.09e6, 2.4e6, true};
  a.contact.burgers.shear = {0.12e6, 0.8e6, 0.03e6, 0.8e6, true};
  a.contact.film = {true, 4e-5, 12.0, 3.0, 1.5};
  a.bonds.enabled = true;
  a.bonds.grain_normal_strength = 2e8;
  a.bonds.grain_shear_strength = 1.5e8;
  a.bonds.normal_strength_sd = 0.03;
  a.bonds.seed = 99;
  a.bonds.bond_new_contacts = true;
  a.bonds.remove_fraction = 0.2;
  a.bonds.removed_friction = 0.7;
  expect_same_scene(a, load_scene_text(show_scene(a), "shown.toml"));

  a.contact.model = "burgers";
  a.contact.burgers.compression_stiffness = 0;
  a.contact.burgers.compression = {1e6, 1e7, 1e6, 5e6, true};
  a.contact.film.enabled = false;
  expect_same_scene(a, load_scene_text(show_scene(a), "shown.toml"));

  Scene b;
  b.run.steps = 10;
  b.material.kt = 1e5;
  b.bonds.enabled = true;
  b.bonds.normal_strength = 2.0;
  b.bonds.shear_strength = std::numeric_limits<double>::infinity();
  expect_same_scene(b, load_scene_text(show_scene(b), "shown.toml"));
}

// Bitumen-law settings that are missing, contradictory or meaningless together are errors
// naming the key (SPEC 5.2-5.5), never silently ignored.
TEST(Scene, BitumenLawErrorsNameTheKey) {
  const std::string burgers = std::string(kMinimal) + R"(
[contact]
model = "burgers-modified"
[contact.burgers]
compression_stiffness = 6e5
)" + testing::kBurgersTensionAndShear;
  EXPECT_NO_THROW(load_scene_text(burgers, "b.toml"));
  expect_scene_error(burgers, "contact.burgers.shear.ck", {"contact.burgers.shear.ck=0"});
  expect_scene_error(burgers, "contact.burgers.tension.spring",
                     {"contact.burgers.tension.spring=1"});
  expect_scene_error(burgers, "contact.burgers.compression_stiffness",
                     {"contact.burgers.compression_stiffness=0"});
  expect_scene_error(burgers, "contact.burgers.compression",
                     {"contact.burgers.compression={km=1,cm=1,kk=1,ck=1}"});
  expect_scene_error(burgers, "contact.burgers.compression", {"contact.model=\"burgers\""});
  expect_scene_error(burgers, "contact.film.enabled", {"contact.film.enabled=true"});
  expect_scene_error(burgers, "contact.normal_damping", {"contact.normal_damping=0.1"});
  expect_scene_error(burgers, "material.kt", {"material.kt=1e5"});
  expect_scene_error(kMinimal, "contact.burgers", {"contact.burgers.compression_stiffness=1"});
  expect_scene_error(kMinimal, "contact.film.enabled", {"contact.film.enabled=true"});
  expect_scene_error(kMinimal, "material.kt", {"material.kt=1e5"});
  expect_scene_error(kMinimal, "bonds.normal_strength", {"bonds.enabled=true"});
  expect_scene_error(kMinimal, "bonds.normal_strength",
                     {"bonds.enabled=true", "bonds.normal_strength=1", "bonds.shear_strength=1",
                      "bonds.grain_normal_strength=1e8"});
  expect_scene_error(kMinimal, "bonds.remove_fraction",
                     {"bonds.enabled=true", "bonds.normal_strength=1", "bonds.shear_strength=1",
                      "bonds.remove_fraction=1.5"});
  expect_scene_error(kMinimal, "bonds.normal_strength_sd", {"bonds.normal_strength_sd=-1"});
  const Scene ok = load_scene_text(kMinimal, "ok.toml",
                                   {"bonds.enabled=true", "bonds.normal_strength=inf",
                                    "bonds.grain_shear_strength=2e8", "material.kt=1e5"});
  EXPECT_TRUE(std::isinf(ok.bonds.normal_strength));
  EXPECT_EQ(ok.material.kt, 1e5);
}

// Triaxial creep (Eq. 7.1-7.2): q and eta together, eta >= 1/3, walls "top" and "lateral"
// without their own servo, and a preparation that keeps the lateral wall.
TEST(Scene, TriaxialCreepKeys) {
  const std::string text = std::string(kMinimal) + R"(
[[wall]]
name = "top"
point = [0.0, 0.0, 0.02]
normal = [0.0, 0.0, -1.0]
radius = 0.01
)";
  const Scene s =
      load_scene_text(text, "t.toml", {"run.deviator_stress=4e5", "run.stress_ratio=0.6"});
  EXPECT_DOUBLE_EQ(s.run.deviator_stress, 4e5);
  expect_scene_error(text, "run.stress_ratio", {"run.deviator_stress=4e5"});
  expect_scene_error(text, "run.stress_ratio", {"run.deviator_stress=4e5", "run.stress_ratio=0.2"});
  expect_scene_error(
      text, "wall[2].servo_stress",
      {"run.deviator_stress=4e5", "run.stress_ratio=0.6", "wall[2].servo_stress=1e5"});
  expect_scene_error(text, "prepare.finish",
                     {"run.deviator_stress=4e5", "run.stress_ratio=0.6", "prepare.enabled=true"});
  expect_scene_error(kMinimal, "run.deviator_stress",
                     {"run.deviator_stress=4e5", "run.stress_ratio=0.6"});
}

TEST(Scene, OverridesChangeValues) {
  const Scene s =
      load_default_scene({"material.friction=0.3", "run.steps=100", "wall[0].velocity=[0,0,-0.2]",
                          "run.name=\"abc\"", "contact.film.aspect_ratio = 12",
                          "run.backend=serial",  // a bare word is a string
                          "wall[3].name=extra", "wall[3].radius=1e-3"});
  EXPECT_DOUBLE_EQ(s.material.friction, 0.3);
  EXPECT_EQ(s.run.steps, 100);
  EXPECT_DOUBLE_EQ(s.walls[0].velocity[2], -0.2);
  EXPECT_EQ(s.run.name, "abc");
  EXPECT_DOUBLE_EQ(s.contact.film.aspect_ratio, 12.0);
  EXPECT_EQ(s.run.backend, "serial");
  ASSERT_EQ(s.walls.size(), 4u);  // wall[size] appends
  EXPECT_EQ(s.walls[3].name, "extra");
}

TEST(Scene, OverrideCreatesMissingTables) {
  // No [domain] and no [pack] in kMinimal: both are created by the overrides.
  const Scene s = load_scene_text(kMinimal, "min.toml",
                                  {"domain.periodic=[true,true,true]", "domain.hi=[1,1,1]",
                                   "pack.region=box", "pack.tile=[2,2,1]"});
  EXPECT_EQ(s.domain.periodic, (std::array<bool, 3>{true, true, true}));
  EXPECT_DOUBLE_EQ(s.domain.hi[0], 1.0);
  EXPECT_EQ(s.pack.region, "box");
  EXPECT_EQ(s.pack.tile, (std::array<int, 3>{2, 2, 1}));
}

TEST(Scene, PlatenNormalIsNormalised) {
  const Scene s = load_scene_text(kMinimal, "min.toml", {"wall[0].normal=[0,3,4]"});
  EXPECT_DOUBLE_EQ(s.walls[0].normal[1], 0.6);
  EXPECT_DOUBLE_EQ(s.walls[0].normal[2], 0.8);
}

TEST(SceneErrors, UnknownKeysAndTables) {
  expect_scene_error(std::string(kMinimal) + "[material]\nfrictoin = 0.3\n", "material.frictoin");
  expect_scene_error(std::string(kMinimal) + "[materials]\nfriction = 0.3\n", "materials");
  expect_scene_error(kMinimal, "wall[1].velocity", {"wall[1].velocity=[1,0,0]"});  // platen key
}

TEST(SceneErrors, UnknownKeyListsAllowedKeys) {
  try {
    load_scene_text(kMinimal, "test.toml", {"material.frictoin=0.3"});
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("friction"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("radius_spread"), std::string::npos) << e.what();
  }
}

TEST(SceneErrors, WrongTypes) {
  expect_scene_error(kMinimal, "run.steps", {"run.steps=1.5"});  // no real for a count
  expect_scene_error(kMinimal, "material.kn", {"material.kn=\"stiff\""});
  expect_scene_error(kMinimal, "domain.periodic", {"domain.periodic=[true,true]"});
  expect_scene_error(kMinimal, "motion.gravity", {"motion.gravity=[0,0,\"down\"]"});
  expect_scene_error(kMinimal, "material", {"material=3"});
}

TEST(SceneErrors, Ranges) {
  expect_scene_error(kMinimal, "material.kn", {"material.kn=-1e7"});
  expect_scene_error(kMinimal, "wall[0].ks", {"wall[0].ks=-1"});
  expect_scene_error(kMinimal, "pack.porosity", {"pack.porosity=1.0"});
  expect_scene_error(kMinimal, "material.friction", {"material.friction=-0.1"});
  expect_scene_error(kMinimal, "wall[1].friction", {"wall[1].friction=-0.1"});
  expect_scene_error(kMinimal, "material.radius", {"material.radius=nan"});
  expect_scene_error(kMinimal, "motion.gravity", {"motion.gravity=[0,0,inf]"});
  expect_scene_error(kMinimal, "motion.local_damping", {"motion.local_damping=1"});
  expect_scene_error(kMinimal, "timestep.safety", {"timestep.safety=0"});
  expect_scene_error(kMinimal, "run.history_every", {"run.history_every=0"});
  expect_scene_error(kMinimal, "run.backend", {"run.backend=gpu"});
  expect_scene_error(kMinimal, "pack.tile", {"pack.tile=[0,1,1]"});
  expect_scene_error(kMinimal, "wall[0].normal", {"wall[0].normal=[0,0,0]"});
  expect_scene_error(kMinimal, "wall[0].remove_at_step", {"wall[0].remove_at_step=-2"});
  expect_scene_error(kMinimal, "wall[2].radius", {"wall[2].name=\"new\""});  // default 0
  expect_scene_error(kMinimal, "run", {"run.steps=0"});                      // no stop criterion
}

// Counts with an upper bound are refused above it with the whole range, never cut down to it.
TEST(SceneErrors, BoundedCountsAreRefusedNotClamped) {
  expect_scene_error(kMinimal, "clumps.release_stages", {"clumps.release_stages=1001"});
  expect_scene_error(kMinimal, "prepare.min_contacts", {"prepare.min_contacts=65"});
  expect_scene_error(kMinimal, "prepare.max_reductions", {"prepare.max_reductions=1048577"});
  expect_scene_error(kMinimal, "prepare.max_enlarge_rounds",
                     {"prepare.max_enlarge_rounds=1048577"});
  expect_scene_error(kMinimal, "prepare.min_contacts", {"prepare.min_contacts=-1"});
  try {
    load_scene_text(kMinimal, "test.toml", {"clumps.release_stages=5000"});
    ADD_FAILURE() << "release_stages = 5000 was accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("an integer in [1, 1000]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("5000"), std::string::npos) << e.what();
  }
  const Scene top = load_scene_text(
      kMinimal, "test.toml",
      {"clumps.release_stages=1000", "prepare.min_contacts=64", "prepare.max_reductions=1048576"});
  EXPECT_EQ(top.clumps.release_stages, 1000);
  EXPECT_EQ(top.prepare.min_contacts, 64);
  EXPECT_EQ(top.prepare.max_reductions, 1048576);
}

TEST(SceneErrors, CrossChecks) {
  expect_scene_error(kMinimal, "wall[1].name", {"wall[1].name=\"bottom\""});
  expect_scene_error(kMinimal, "wall[0].name", {"wall[0].name=\"\""});
  expect_scene_error(kMinimal, "pack.region", {"pack.region=box"});  // needs periodic x, y, z
  expect_scene_error(kMinimal, "domain.hi", {"domain.periodic=[true,false,false]"});
  expect_scene_error(kMinimal, "domain.strain_rate", {"domain.strain_rate=[0,0,1]"});
}

// run.max_distortional_strain reads the sample gauges (SPEC 8), which need a "bottom" and a
// "top" platen: kMinimal has no "top" and is refused; with one the key loads, ends the stage
// by itself (no run.steps) and shows and loads back.
TEST(SceneErrors, DistortionalStrainStopNeedsBothPlatens) {
  const std::string stop = "run.max_distortional_strain=0.085";
  expect_scene_error(kMinimal, "run.max_distortional_strain", {stop});
  const std::vector<std::string> top = {"wall[2].name=\"top\"", "wall[2].radius=0.01",
                                        "wall[2].point=[0,0,0.02]", "wall[2].normal=[0,0,-1]",
                                        "run.steps=0"};
  std::vector<std::string> with_top = top;
  with_top.push_back(stop);
  const Scene s = load_scene_text(kMinimal, "test.toml", with_top);
  EXPECT_DOUBLE_EQ(s.run.max_distortional_strain, 0.085);
  expect_same_scene(s, load_scene_text(show_scene(s), "shown.toml"));
  with_top.back() = "run.max_distortional_strain=1.5";
  expect_scene_error(kMinimal, "run.max_distortional_strain", with_top);
  expect_scene_error(kMinimal, "run", top);  // no end at all
}

TEST(SceneErrors, BadOverrides) {
  expect_scene_error(kMinimal, "material.friction", {"material.friction"});  // no '='
  expect_scene_error(kMinimal, "wall[5]", {"wall[5].kn=1"});
  expect_scene_error(kMinimal, "wall[x].kn=1", {"wall[x].kn=1"});
  expect_scene_error(kMinimal, "wall", {"wall.kn=1"});
  expect_scene_error(kMinimal, "run.steps", {"run.steps.x=1"});
}

TEST(SceneErrors, SyntaxErrorHasLine) {
  try {
    load_scene_text("[run]\nsteps = = 3\n", "bad.toml");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.line, 2);
    EXPECT_GT(e.column, 0);
    EXPECT_EQ(std::string(e.what()).rfind("bad.toml:2:", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("expected"), std::string::npos) << e.what();
  }
}

TEST(SceneErrors, WhatFormat) {
  const SceneError e("configs/x.toml", "material.friction", "a number >= 0", "-0.3");
  EXPECT_STREQ(e.what(), "configs/x.toml: material.friction: expected a number >= 0, got -0.3");
}

}  // namespace
}  // namespace dem

namespace dem {
namespace {

// pack.scale multiplies the specimen geometry (pack region, walls, box, count^3) at load and
// is 1 afterwards, so a shown scene reloads to the same lengths.
TEST(Scene, PackScaleMultipliesEveryLengthOnce) {
  const Scene a = load_scene_text(kMinimal, "a.toml",
                                  {"pack.count=1000", "wall[0].point=[0.0,0.0,0.002]",
                                   "wall[1].height=0.03", "pack.scale=2.0"});
  const Scene one = load_scene_text(kMinimal, "one.toml");
  EXPECT_DOUBLE_EQ(a.pack.height, 2.0 * one.pack.height);
  EXPECT_DOUBLE_EQ(a.pack.diameter, 2.0 * one.pack.diameter);
  EXPECT_EQ(a.pack.count, 8000);
  EXPECT_DOUBLE_EQ(a.walls[0].point[2], 0.004);
  EXPECT_DOUBLE_EQ(a.walls[0].radius, 0.02);
  EXPECT_DOUBLE_EQ(a.walls[1].radius, 0.02);
  EXPECT_DOUBLE_EQ(a.walls[1].height, 0.06);
  EXPECT_DOUBLE_EQ(a.pack.scale, 1.0);
  const Scene shown = load_scene_text(show_scene(a), "shown.toml");
  EXPECT_DOUBLE_EQ(shown.pack.height, a.pack.height);
  EXPECT_DOUBLE_EQ(shown.walls[1].radius, a.walls[1].radius);
  expect_scene_error(kMinimal, "pack.scale", {"pack.scale=0"});
  expect_scene_error(kMinimal, "pack.scale", {"pack.scale=-1.5"});
}

}  // namespace
}  // namespace dem
