// Scene loading (docs/scene-reference.md): parse the TOML document (syntax errors carry
// line/column), apply the --set overrides to the parsed table, then read every table into
// Scene with type and range checks. Unknown keys are errors so that a typo never falls back
// to a default silently. The per-table checks are in table_reader.hpp, the overrides in
// scene_overrides.hpp.
#include "scene/load_scene.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <numbers>
#include <sstream>

#include "scene/ball_file.hpp"
#include "scene/default_scene.hpp"
#include "scene/read_keys.hpp"
#include "scene/scene_error.hpp"
#include "scene/scene_extends.hpp"
#include "scene/scene_overrides.hpp"
#include "scene/scene_schema.hpp"
#include "scene/table_reader.hpp"

namespace dem {
namespace {

using scene_detail::apply_override;
using scene_detail::describe;
using scene_detail::in_quotes;
using scene_detail::overrides_key;
using scene_detail::read_key;
using scene_detail::read_keys;
using scene_detail::TableReader;
using scene_detail::vector_text;
using scene_detail::with_override_note;

// ------------------------------------------------------------------------------- sections

const toml::table* section(const std::string& file, const toml::table& root, const char* name) {
  const toml::node* n = root.get(name);
  if (!n) return nullptr;  // a missing table keeps all its defaults
  if (!n->is_table()) throw SceneError(file, name, fmt::format("a table [{}]", name), describe(*n));
  return n->as_table();
}

RunSettings read_run(const std::string& file, const toml::table& root) {
  RunSettings s;
  TableReader r(file, "run", section(file, root, "run"));
  read_keys(r, s, scene_schema::run_schema());
  r.finish("[run]");
  if (s.steps == 0 && s.time == 0.0 && s.max_axial_strain == 0.0 &&
      s.max_distortional_strain == 0.0)
    throw SceneError(file, "run",
                     "run.steps, run.time, run.max_axial_strain or run.max_distortional_strain "
                     "> 0 (the main stage needs an end)",
                     "all four are 0");
  return s;
}

// The stiffness keys of the linear and Burgers models, or the elastic constants of
// "hertz-mindlin": a key of the other kind is rejected rather than ignored.
MaterialSettings read_material(const std::string& file, const toml::table& root, bool hertz) {
  MaterialSettings s;
  TableReader r(file, "material", section(file, root, "material"));
  read_keys(r, s, scene_schema::material_schema(), {.hertz = hertz});
  r.finish(hertz ? "[material] with contact.model = \"hertz-mindlin\"" : "[material]");
  return s;
}

BurgersSet read_burgers_set(const std::string& file, const std::string& path,
                            const toml::table* table) {
  BurgersSet b;
  if (!table) return b;
  TableReader r(file, path, table);
  read_keys(r, b, scene_schema::burgers_set_schema());
  r.finish("[" + path + "] (km, cm, kk, ck)");
  b.given = true;
  return b;
}

BurgersSettings read_burgers(const std::string& file, const toml::table* table,
                             const std::string& model) {
  BurgersSettings b;
  TableReader r(file, "contact.burgers", table);
  b.compression = read_burgers_set(file, "contact.burgers.compression", r.table("compression"));
  b.tension = read_burgers_set(file, "contact.burgers.tension", r.table("tension"));
  b.shear = read_burgers_set(file, "contact.burgers.shear", r.table("shear"));
  read_keys(r, b, scene_schema::burgers_schema());
  r.finish("[contact.burgers]");
  if (model == "linear" || model == "hertz-mindlin") {
    if (table)
      throw SceneError(file, "contact.burgers",
                       fmt::format("no [contact.burgers] table for model \"{}\"", model),
                       "a [contact.burgers] table");
    return b;
  }
  const bool modified = model == "burgers-modified";
  if (!b.tension.given)
    throw SceneError(file, "contact.burgers.tension", "a table with km, cm, kk, ck (N/m, N s/m)",
                     "no table");
  if (!b.shear.given)
    throw SceneError(file, "contact.burgers.shear", "a table with km, cm, kk, ck (N/m, N s/m)",
                     "no table");
  if (modified && b.compression.given)
    throw SceneError(file, "contact.burgers.compression",
                     "no table for model \"burgers-modified\" (compression is elastic: "
                     "contact.burgers.compression_stiffness)",
                     "a table");
  if (modified && !(b.compression_stiffness > 0))
    throw SceneError(file, "contact.burgers.compression_stiffness",
                     "a number > 0 (Ec, N/m) for model \"burgers-modified\"",
                     fmt::format("{}", b.compression_stiffness));
  if (!modified && !b.compression.given)
    throw SceneError(file, "contact.burgers.compression",
                     "a table with km, cm, kk, ck for model \"burgers\"", "no table");
  if (!modified && b.compression_stiffness != 0)
    throw SceneError(file, "contact.burgers.compression_stiffness",
                     "no value for model \"burgers\" (it is the Ec of \"burgers-modified\")",
                     fmt::format("{}", b.compression_stiffness));
  return b;
}

FilmSettings read_film(const std::string& file, const toml::table* table) {
  FilmSettings f;
  TableReader r(file, "contact.film", table);
  read_keys(r, f, scene_schema::film_schema());
  r.finish("[contact.film]");
  return f;
}

ContactSettings read_contact(const std::string& file, const toml::table& root) {
  ContactSettings s;
  TableReader r(file, "contact", section(file, root, "contact"));
  read_keys(r, s, scene_schema::contact_schema());
  s.burgers = read_burgers(file, r.table("burgers"), s.model);
  s.film = read_film(file, r.table("film"));
  r.finish("[contact]");
  if (s.film.enabled && (s.model == "linear" || s.model == "hertz-mindlin"))
    throw SceneError(file, "contact.film.enabled",
                     fmt::format("false for model \"{}\" (the film factor scales the tensile "
                                 "Burgers set)",
                                 s.model),
                     "true");
  return s;
}

BondSettings read_bonds(const std::string& file, const toml::table& root) {
  BondSettings s;
  TableReader r(file, "bonds", section(file, root, "bonds"));
  const bool direct_n = r.has("normal_strength"), grain_n = r.has("grain_normal_strength");
  const bool direct_s = r.has("shear_strength"), grain_s = r.has("grain_shear_strength");
  read_keys(r, s, scene_schema::bond_schema());
  r.finish("[bonds]");
  if (!s.enabled) return s;
  auto one_of = [&](bool direct, bool grain, const char* d, const char* g) {
    if (direct == grain)
      throw SceneError(file, std::string("bonds.") + d,
                       fmt::format("exactly one of bonds.{} (N) and bonds.{} (Pa)", d, g),
                       direct ? "both are set" : "neither is set");
  };
  one_of(direct_n, grain_n, "normal_strength", "grain_normal_strength");
  one_of(direct_s, grain_s, "shear_strength", "grain_shear_strength");
  return s;
}

MotionSettings read_motion(const std::string& file, const toml::table& root) {
  MotionSettings s;
  TableReader r(file, "motion", section(file, root, "motion"));
  read_keys(r, s, scene_schema::motion_schema());
  r.finish("[motion]");
  return s;
}

TimestepSettings read_timestep(const std::string& file, const toml::table& root) {
  TimestepSettings s;
  TableReader r(file, "timestep", section(file, root, "timestep"));
  read_keys(r, s, scene_schema::timestep_schema());
  r.finish("[timestep]");
  return s;
}

NeighbourSettings read_neighbour(const std::string& file, const toml::table& root) {
  NeighbourSettings s;
  TableReader r(file, "neighbour", section(file, root, "neighbour"));
  read_keys(r, s, scene_schema::neighbour_schema());
  r.finish("[neighbour]");
  return s;
}

DomainSettings read_domain(const std::string& file, const toml::table& root) {
  DomainSettings s;
  TableReader r(file, "domain", section(file, root, "domain"));
  read_keys(r, s, scene_schema::domain_schema());
  r.finish("[domain]");
  for (int a = 0; a < 3; ++a) {
    const char axis = "xyz"[a];
    if (s.periodic[a] && !(s.hi[a] > s.lo[a]))
      r.fail("hi", fmt::format("hi > lo on periodic axis {} (lo = {})", axis, s.lo[a]),
             vector_text(s.hi));
    // Only the periodic box deforms affinely; a rate on a walled axis would be ignored.
    if (!s.periodic[a] && s.strain_rate[a] != 0.0)
      r.fail("strain_rate", fmt::format("0 on non-periodic axis {}", axis),
             vector_text(s.strain_rate));
  }
  return s;
}

PackSettings read_pack(const std::string& file, const toml::table& root,
                       const DomainSettings& domain) {
  PackSettings s;
  const toml::table* table = section(file, root, "pack");
  TableReader r(file, "pack", table);
  const bool ball_file = r.has("file");
  read_keys(r, s, scene_schema::pack_schema(), {.ball_file = ball_file});
  if (ball_file) {  // placed balls: none of the packing keys applies
    for (auto&& [k, v] : *table)
      if (k.str() != "file")
        r.fail(k.str(), "no other [pack] key beside pack.file (the balls are read, not packed)",
               describe(v));
    return s;
  }
  r.finish("[pack]");
  const bool all_periodic = domain.periodic[0] && domain.periodic[1] && domain.periodic[2];
  if (s.region == "box" && !all_periodic)
    r.fail("region", "\"cylinder\", or domain.periodic = [true, true, true] for \"box\"",
           fmt::format("\"box\" with domain.periodic = [{}, {}, {}]", domain.periodic[0],
                       domain.periodic[1], domain.periodic[2]));
  if (s.region != "box" && s.tile != std::array<int, 3>{1, 1, 1})
    r.fail("tile", "[1, 1, 1] unless pack.region = \"box\" (only a periodic pack tiles)",
           fmt::format("[{}, {}, {}]", s.tile[0], s.tile[1], s.tile[2]));
  return s;
}

ClumpSettings read_clumps(const std::string& file, const toml::table& root) {
  ClumpSettings s;
  TableReader r(file, "clumps", section(file, root, "clumps"));
  read_keys(r, s, scene_schema::clump_schema());
  r.finish("[clumps]");
  return s;
}

// Platens and cylinders share the common keys; each type has its own motion and shape keys,
// and a key of the other type is rejected rather than ignored.
PrepareSettings read_prepare(const std::string& file, const toml::table& root) {
  PrepareSettings s;
  TableReader r(file, "prepare", section(file, root, "prepare"));
  read_keys(r, s, scene_schema::prepare_schema());
  r.finish("[prepare]");
  if (s.enabled && s.finish == "isotropic-servo" && !(s.confining_stress > 0))
    throw SceneError(file, "prepare.confining_stress",
                     "a number > 0 (Pa) for finish = \"isotropic-servo\"",
                     fmt::format("{}", s.confining_stress));
  return s;
}

WallSettings read_wall(const std::string& file, const toml::node& node, std::size_t index,
                       bool hertz) {
  const std::string path = fmt::format("wall[{}]", index);
  if (!node.is_table()) throw SceneError(file, path, "a table ([[wall]] entry)", describe(node));
  WallSettings w;
  TableReader r(file, path, node.as_table());
  read_key(r, w, scene_schema::wall_schema(), "type");  // the type decides the other keys
  const bool platen = w.type == "platen";
  read_keys(r, w, scene_schema::wall_schema(), {.hertz = hertz, .platen = platen});
  // The servo gain (SPEC 6) is made of the wall's linear stiffness kn.
  if (hertz && w.servo_stress)
    r.fail("servo_stress",
           "no value with contact.model = \"hertz-mindlin\" (the servo gain "
           "needs a linear wall stiffness kn)",
           fmt::format("{}", *w.servo_stress));
  const bool moving = platen ? (w.velocity != Vec3d{0.0, 0.0, 0.0}) : w.radial_velocity != 0;
  if (w.servo_stress && moving)
    r.fail(platen ? "velocity" : "radial_velocity",
           "no prescribed motion on a servo-controlled wall (servo_stress is set)",
           platen ? vector_text(w.velocity) : fmt::format("{}", w.radial_velocity));
  r.finish(platen ? "a platen wall" : "a cylinder wall");
  if (platen) {
    const double norm = std::hypot(w.normal[0], w.normal[1], w.normal[2]);
    if (!(norm > 0.0)) r.fail("normal", "a non-zero vector", vector_text(w.normal));
    // Keep an already-unit normal bit for bit, so that show/load round-trips exactly.
    if (std::abs(norm - 1.0) > 4 * std::numeric_limits<double>::epsilon())
      for (double& c : w.normal) c /= norm;
  }
  return w;
}

std::vector<WallSettings> read_walls(const std::string& file, const toml::table& root, bool hertz) {
  std::vector<WallSettings> walls;
  const toml::node* n = root.get("wall");
  if (!n) return walls;
  auto* array = n->as_array();
  if (!array) throw SceneError(file, "wall", "an array of tables ([[wall]])", describe(*n));
  for (std::size_t i = 0; i < array->size(); ++i) {
    walls.push_back(read_wall(file, (*array)[i], i, hertz));
    for (std::size_t j = 0; j < i; ++j) {
      if (walls[j].name == walls[i].name)
        throw SceneError(file, fmt::format("wall[{}].name", i), "a name no other wall uses",
                         fmt::format("{} (also wall[{}])", in_quotes(walls[i].name), j));
    }
  }
  return walls;
}

BallSettings read_ball(const std::string& file, const toml::node& node, std::size_t index,
                       const MaterialSettings& material) {
  const std::string path = fmt::format("ball[{}]", index);
  if (!node.is_table()) throw SceneError(file, path, "a table ([[ball]] entry)", describe(node));
  BallSettings b;
  b.radius = material.radius;
  TableReader r(file, path, node.as_table());
  read_keys(r, b, scene_schema::ball_schema());
  r.finish("a [[ball]] table");
  check_ball(file, path, b);
  return b;
}

// Placed balls (docs/ball-files.md): [[ball]] tables, or the ball file pack.file, resolved
// relative to the scene file's folder (`base`) and kept as an absolute path.
void read_placed_balls(const std::string& file, const toml::table& root,
                       const std::filesystem::path& base, Scene& scene) {
  if (const toml::node* n = root.get("ball")) {
    auto* array = n->as_array();
    if (!array) throw SceneError(file, "ball", "an array of tables ([[ball]])", describe(*n));
    if (root.get("pack"))
      throw SceneError(file, "pack",
                       "no [pack] table beside [[ball]] tables (the balls are placed, not packed)",
                       "a [pack] table");
    for (std::size_t i = 0; i < array->size(); ++i)
      scene.balls.push_back(read_ball(file, (*array)[i], i, scene.material));
    if (scene.balls.empty())
      throw SceneError(file, "ball", "at least one [[ball]] table", "an empty array");
  }
  if (!scene.pack.file.empty()) {
    scene.pack.file = std::filesystem::absolute(base / scene.pack.file).lexically_normal().string();
    scene.balls = read_ball_file(scene.pack.file);
  }
  if (scene.balls.empty()) {
    // Packing grows and settles with the linear law of material.kn (SPEC 7).
    if (scene.contact.model == "hertz-mindlin")
      throw SceneError(file, "contact.model",
                       "\"hertz-mindlin\" with placed balls only ([[ball]] tables or pack.file; "
                       "packing uses the linear law)",
                       "\"hertz-mindlin\" with a packed specimen");
    return;
  }
  const char* source = scene.pack.file.empty() ? "[[ball]] tables" : "pack.file";
  if (scene.prepare.enabled)
    throw SceneError(
        file, "prepare.enabled",
        fmt::format("false with placed balls ({}): SPEC 7 prepares a packed specimen", source),
        "true");
}

// run.protocol = "cycle" (src/protocol/cycle_protocol.hpp) holds every boundary: a scene that
// also moves one is contradictory.
void check_cycle_protocol(const std::string& file, const Scene& scene) {
  if (scene.run.protocol != "cycle") return;
  const std::string expected =
      "no boundary motion with run.protocol = \"cycle\" (it holds the walls and the box; "
      "run.protocol = \"compress\" moves them)";
  const Vec3d& rate = scene.domain.strain_rate;
  if (rate[0] != 0 || rate[1] != 0 || rate[2] != 0)
    throw SceneError(file, "domain.strain_rate", expected,
                     fmt::format("[{}, {}, {}]", rate[0], rate[1], rate[2]));
  if (scene.run.deviator_stress > 0)
    throw SceneError(file, "run.deviator_stress", expected,
                     fmt::format("{}", scene.run.deviator_stress));
  for (std::size_t i = 0; i < scene.walls.size(); ++i) {
    const WallSettings& w = scene.walls[i];
    const std::string key = fmt::format("wall[{}].", i);
    if (w.velocity[0] != 0 || w.velocity[1] != 0 || w.velocity[2] != 0)
      throw SceneError(file, key + "velocity", expected,
                       fmt::format("[{}, {}, {}]", w.velocity[0], w.velocity[1], w.velocity[2]));
    if (w.radial_velocity != 0)
      throw SceneError(file, key + "radial_velocity", expected,
                       fmt::format("{}", w.radial_velocity));
    if (w.servo_stress)
      throw SceneError(file, key + "servo_stress", expected, fmt::format("{}", *w.servo_stress));
    if (w.remove_at_step >= 0)
      throw SceneError(file, key + "remove_at_step", expected, fmt::format("{}", w.remove_at_step));
  }
}

// Triaxial creep needs both q and eta, eta >= 1/3 (P >= 0), a "top" platen and a "lateral"
// cylinder that the walls do not servo-control themselves.
void check_triaxial(const std::string& file, const Scene& scene) {
  const RunSettings& r = scene.run;
  if ((r.deviator_stress > 0) != (r.stress_ratio > 0))
    throw SceneError(file, r.deviator_stress > 0 ? "run.stress_ratio" : "run.deviator_stress",
                     "a number > 0 (run.deviator_stress and run.stress_ratio go together)", "0");
  if (!(r.deviator_stress > 0)) return;
  if (r.stress_ratio < 1.0 / 3.0)
    throw SceneError(file, "run.stress_ratio",
                     "a number >= 1/3 (the confining stress q (eta - 1/3) must be >= 0)",
                     fmt::format("{}", r.stress_ratio));
  for (const char* name : {"top", "lateral"}) {
    const auto it = std::find_if(scene.walls.begin(), scene.walls.end(),
                                 [&](const WallSettings& w) { return w.name == name; });
    if (it == scene.walls.end())
      throw SceneError(file, "run.deviator_stress",
                       fmt::format("a [[wall]] named \"{}\" for triaxial creep", name), "none");
    if (it->servo_stress)
      throw SceneError(file, fmt::format("wall[{}].servo_stress", it - scene.walls.begin()),
                       "no value: triaxial creep (run.deviator_stress) sets the servo targets",
                       fmt::format("{}", *it->servo_stress));
  }
  if (scene.prepare.enabled && scene.prepare.finish == "remove-lateral")
    throw SceneError(
        file, "prepare.finish",
        "\"isotropic-servo\" or \"none\" for triaxial creep (the lateral wall confines)",
        "\"remove-lateral\"");
}

// The distortional strain stop reads the sample gauges, which need both platens (SPEC 8).
void check_distortional_stop(const std::string& file, const Scene& scene) {
  if (!(scene.run.max_distortional_strain > 0)) return;
  for (const char* name : {"bottom", "top"})
    if (std::none_of(scene.walls.begin(), scene.walls.end(),
                     [&](const WallSettings& w) { return w.name == name; }))
      throw SceneError(file, "run.max_distortional_strain",
                       fmt::format("0 (off) without a [[wall]] named \"{}\" (the sample's "
                                   "distortional strain needs both platens)",
                                   name),
                       fmt::format("{}", scene.run.max_distortional_strain));
}

// The pack's solid fraction, ball volume / region volume, cannot exceed 1 (issue 34.10: with
// material.radius_spread = 0.9 the porosity-derived count, which takes every ball at the mean
// radius, gave 1.13). A uniform radius on R (1 +- s) has the mean volume (4/3) pi R^3 (1 + s^2).
void check_pack_fraction(const std::string& file, const Scene& scene) {
  const PackSettings& p = scene.pack;
  const double r = scene.material.radius, s = scene.material.radius_spread;
  double volume = std::numbers::pi * 0.25 * p.diameter * p.diameter * p.height;
  if (p.region == "box") {
    volume = 1;
    for (int a = 0; a < 3; ++a) volume *= scene.domain.hi[a] - scene.domain.lo[a];
  }
  if (!(volume > 0) || !(r > 0)) return;
  const double ball = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double count =
      p.count > 0
          ? static_cast<double>(p.count)
          : std::round(3.0 * volume * (1.0 - p.porosity) / (4.0 * std::numbers::pi * r * r * r));
  const double fraction = count * ball * (1.0 + s * s) / volume;
  if (fraction <= 1.0) return;
  throw SceneError(
      file, s > 0 ? "material.radius_spread" : (p.count > 0 ? "pack.count" : "pack.porosity"),
      fmt::format("a pack of solid fraction <= 1 (ball volume / region volume; {} balls of mean "
                  "volume (4/3) pi R^3 (1 + spread^2) give {:.4g})",
                  static_cast<std::int64_t>(count), fraction),
      fmt::format("{}", s > 0 ? s : (p.count > 0 ? static_cast<double>(p.count) : p.porosity)));
}

// Settings that only mean something together (SPEC 5.2-5.5): refused rather than ignored.
void check_contact_combination(const std::string& file, const Scene& scene) {
  const bool bonds = scene.bonds.enabled;
  const bool linear = scene.contact.model == "linear";
  if (scene.material.kt && *scene.material.kt != scene.material.kn && !(bonds && linear))
    throw SceneError(file, "material.kt",
                     "no value, or material.kn, unless [bonds] enabled = true with model "
                     "\"linear\" (only a bonded contact is in tension; the Burgers models "
                     "have their own tension set)",
                     fmt::format("{}", *scene.material.kt));
  if (scene.bonds.unbonded_shear == "frictional" && (linear || !bonds))
    throw SceneError(file, "bonds.unbonded_shear",
                     "\"burgers\" unless [bonds] enabled = true with a Burgers model (the "
                     "linear model's shear is already a frictional spring)",
                     "\"frictional\"");
  if (scene.bonds.unbonded_shear == "frictional" && !(scene.material.ks > 0))
    throw SceneError(file, "material.ks",
                     "> 0: the shear spring of unbonded contacts with bonds.unbonded_shear = "
                     "\"frictional\"",
                     fmt::format("{}", scene.material.ks));
  if (bonds && scene.contact.model == "hertz-mindlin")
    throw SceneError(file, "bonds.enabled",
                     "false for contact.model = \"hertz-mindlin\" (bonds are linear, SPEC 5.3)",
                     "true");
  if (scene.contact.film.enabled && !bonds)
    throw SceneError(file, "contact.film.enabled",
                     "false unless [bonds] enabled = true (the film factor acts in tension, "
                     "which needs a bond)",
                     "true");
  if ((scene.contact.normal_damping > 0 || scene.contact.shear_damping > 0) && (bonds || !linear))
    throw SceneError(
        file, scene.contact.normal_damping > 0 ? "contact.normal_damping" : "contact.shear_damping",
        "0 (viscous dashpots exist only in the plain linear model without bonds)",
        fmt::format("{}", std::max(scene.contact.normal_damping, scene.contact.shear_damping)));
}

// pack.scale (scene.hpp): the ball radius stays, so the ball count grows with scale^3.
void apply_pack_scale(Scene& scene) {
  const double f = scene.pack.scale;
  if (f == 1.0) return;
  scene.pack.height *= f;
  scene.pack.diameter *= f;
  if (scene.pack.count > 0)
    scene.pack.count = static_cast<std::int64_t>(std::llround(scene.pack.count * f * f * f));
  for (double& x : scene.domain.lo) x *= f;
  for (double& x : scene.domain.hi) x *= f;
  for (WallSettings& w : scene.walls) {
    for (double& x : w.point) x *= f;
    w.radius *= f;
    w.height *= f;
  }
  scene.pack.scale = 1.0;
}

Scene read_scene(const std::string& file, const toml::table& root,
                 const std::filesystem::path& base) {
  static constexpr std::string_view kTables[] = {
      "run",    "material", "contact", "bonds",  "motion", "timestep", "neighbour",
      "domain", "pack",     "prepare", "clumps", "wall",   "ball"};
  for (auto&& [k, v] : root) {
    if (std::find(std::begin(kTables), std::end(kTables), k.str()) == std::end(kTables))
      throw SceneError(file, std::string(k.str()),
                       "a top-level table ([run], [material], [contact], [bonds], [motion], "
                       "[timestep], [neighbour], [domain], [pack], [prepare], [clumps]), "
                       "[[wall]] or [[ball]]",
                       "an unknown key");
  }
  Scene scene;
  scene.run = read_run(file, root);
  scene.contact = read_contact(file, root);
  const bool hertz = scene.contact.model == "hertz-mindlin";
  scene.material = read_material(file, root, hertz);
  scene.bonds = read_bonds(file, root);
  scene.motion = read_motion(file, root);
  scene.timestep = read_timestep(file, root);
  scene.neighbour = read_neighbour(file, root);
  scene.domain = read_domain(file, root);
  scene.pack = read_pack(file, root, scene.domain);
  scene.prepare = read_prepare(file, root);
  scene.clumps = read_clumps(file, root);
  scene.walls = read_walls(file, root, hertz);
  read_placed_balls(file, root, base, scene);
  apply_pack_scale(scene);
  check_triaxial(file, scene);
  check_distortional_stop(file, scene);
  check_cycle_protocol(file, scene);
  check_contact_combination(file, scene);
  check_pack_fraction(file, scene);
  if (scene.clumps.enabled) {
    const ClumpSettings& c = scene.clumps;
    if (!scene.prepare.enabled)
      throw SceneError(file, "clumps.enabled",
                       "false unless prepare.enabled = true (C1 replaces prepared spheres)",
                       "true");
    const auto& w = scene.walls;
    if (std::none_of(w.begin(), w.end(), [&](const WallSettings& x) {
          return x.name == c.top_wall && x.type == "platen";
        }))
      throw SceneError(file, "clumps.top_wall", "the name of a platen [[wall]]",
                       in_quotes(c.top_wall));
    if (std::none_of(w.begin(), w.end(),
                     [](const WallSettings& x) { return x.type == "cylinder"; }))
      throw SceneError(file, "clumps.enabled",
                       "false unless a cylinder [[wall]] holds the specimen laterally", "true");
    if (!(c.release_stress < c.compaction_stress))
      throw SceneError(
          file, "clumps.release_stress",
          fmt::format("a stress below clumps.compaction_stress = {} Pa", c.compaction_stress),
          fmt::format("{}", c.release_stress));
  }
  if (scene.prepare.enabled && scene.prepare.finish == "remove-lateral") {
    const auto& w = scene.walls;
    if (std::none_of(w.begin(), w.end(),
                     [&](const WallSettings& x) { return x.name == scene.prepare.lateral_wall; }))
      throw SceneError(file, "prepare.lateral_wall", "the name of a [[wall]]",
                       in_quotes(scene.prepare.lateral_wall));
  }
  return scene;
}

// Overrides, then validation, of a parsed (and, for files, extends-resolved) document.
Scene load_document(toml::table root, const std::string& source_name,
                    const std::vector<std::string>& overrides, const std::filesystem::path& base) {
  for (const std::string& o : overrides) {
    try {
      apply_override(root, source_name, o);
    } catch (const SceneError& e) {
      throw with_override_note(e, o);
    }
  }
  try {
    Scene scene = read_scene(source_name, root, base);
    scene.source = source_name;
    return scene;
  } catch (const SceneError& e) {
    // A bad value that came from --set is not in the file: say where it came from.
    for (auto o = overrides.rbegin(); o != overrides.rend(); ++o) {
      if (overrides_key(*o, e.key)) throw with_override_note(e, *o);
    }
    throw;
  }
}

}  // namespace

Scene load_scene_text(std::string_view toml, const std::string& source_name,
                      const std::vector<std::string>& overrides) {
  toml::table root = scene_detail::parse_document(toml, source_name);
  scene_detail::reject_extends(root, source_name);
  return load_document(std::move(root), source_name, overrides, {});
}

Scene load_scene_file(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw SceneError(path, "", "a scene file",
                     std::filesystem::exists(path, ec) ? "not a regular file" : "no such file");
  toml::table root =
      scene_detail::parse_document(scene_detail::read_scene_text(path, path, ""), path);
  scene_detail::resolve_extends(root, path);
  return load_document(std::move(root), path, overrides, std::filesystem::path(path).parent_path());
}

Scene load_default_scene(const std::vector<std::string>& overrides) {
  return load_scene_text(default_scene_toml(), std::string(kEmbeddedDefaultSource), overrides);
}

}  // namespace dem
