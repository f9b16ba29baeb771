// The scene schema: every key of a scene declared once (docs/scene-reference.md). A key names
// its Scene field, unit, range, allowed values, SPEC section and meaning; its type and default
// come from the field. The loader (load_scene.cpp, read_keys.hpp), `dem show`
// (show_scene.cpp) and the key tables of docs/scene-reference.md (scene_reference.hpp) all
// read these declarations, so a key cannot be read, printed and documented differently.
// Rules between keys (e.g. "exactly one of bonds.normal_strength and
// bonds.grain_normal_strength") stay in load_scene.cpp. Host-only.
#pragma once

#include <array>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "scene/key_range.hpp"
#include "scene/scene.hpp"

namespace dem::scene_schema {

using scene_detail::Range;

// The scenes a key belongs to; a key that does not apply is an error when given (it would be
// ignored otherwise), is not printed by `dem show`, and is marked in the key tables.
enum class Applies : std::uint8_t {
  always,
  stiffness_models,  // contact.model other than "hertz-mindlin": constant stiffnesses
  hertz,             // contact.model = "hertz-mindlin": elastic constants
  platen,            // wall.type = "platen"
  cylinder,          // wall.type = "cylinder"
  packed,            // pack.file unset: the balls are packed
  ball_file,         // pack.file set: the balls are read, no other [pack] key
};

// What the Applies conditions are judged on.
struct Context {
  bool hertz = false;
  bool platen = true;
  bool ball_file = false;
};

bool applies(Applies a, const Context& c);

// The "applies to" cell of the key tables ("" for always).
std::string_view applies_text(Applies a);

// The Scene field of a key, by its C++ type: double (real), optional<double> (a real without a
// default), int64 / int (integer), uint64 (seed), string (a choice among `choices`, or with no
// choices a non-empty name; a choice whose default is empty is unset unless given), bool,
// Vec3d (3 reals), array<bool, 3> (3 booleans), array<int, 3> (3 integers >= 1).
template <class S>
using Field = std::variant<double S::*, std::optional<double> S::*, std::int64_t S::*, int S::*,
                           std::uint64_t S::*, std::string S::*, bool S::*, Vec3d S::*,
                           std::array<bool, 3> S::*, std::array<int, 3> S::*>;

// The allowed values of a string key (none: any non-empty string). A class of its own: GCC 12
// fails (an internal error) on a std::vector member with a default in a template aggregate.
struct Choices {
  Choices() noexcept {}
  Choices(std::initializer_list<std::string_view> values) : values(values) {}
  bool empty() const { return values.empty(); }
  std::vector<std::string_view> values;
};

template <class S>
struct Key {
  const char* name;
  Field<S> field;
  const char* unit = "-";  // SI unit, "-" dimensionless
  Range range{};           // reals: the allowed interval
  std::int64_t min = 0;    // integers: the allowed [min, max]
  std::int64_t max = std::numeric_limits<std::int64_t>::max();
  Choices choices{};  // strings: the allowed values
  Applies applies = Applies::always;
  // Set for a key that must be given: the "expected ..." of the error when it is absent.
  const char* required = nullptr;
  const char* default_text = nullptr;  // key tables: the default when it is not the field's
  const char* allowed_text = nullptr;  // key tables: "allowed" when the range does not say it
  const char* spec = nullptr;          // SPEC section (nullptr: the table's)
  const char* brief = "";              // `dem show`: "# unit, brief"
  const char* meaning = nullptr;       // key tables (nullptr: brief)
  // `dem show` prints the key only when this holds (nullptr: always; an unset optional is
  // never printed).
  bool (*shown)(const S&) = nullptr;
};

template <class S>
struct TableSchema {
  const char* id;    // "run", "contact.burgers.<set>", "wall": the docs' block name
  const char* spec;  // SPEC section of its keys ("-": none)
  std::vector<Key<S>> keys;
};

const TableSchema<RunSettings>& run_schema();
const TableSchema<MaterialSettings>& material_schema();
const TableSchema<ContactSettings>& contact_schema();
const TableSchema<BurgersSettings>& burgers_schema();
const TableSchema<BurgersSet>& burgers_set_schema();
const TableSchema<FilmSettings>& film_schema();
const TableSchema<BondSettings>& bond_schema();
const TableSchema<MotionSettings>& motion_schema();
const TableSchema<TimestepSettings>& timestep_schema();
const TableSchema<NeighbourSettings>& neighbour_schema();
const TableSchema<DomainSettings>& domain_schema();
const TableSchema<PackSettings>& pack_schema();
const TableSchema<BallSettings>& ball_schema();
const TableSchema<PrepareSettings>& prepare_schema();
const TableSchema<ClumpSettings>& clump_schema();
const TableSchema<WallSettings>& wall_schema();

// The precision a scene without run.precision runs at: this build's ("double" or "float").
std::string_view build_precision();

}  // namespace dem::scene_schema
