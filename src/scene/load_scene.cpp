// Scene loading (docs/scene-reference.md): parse the TOML document (syntax errors carry
// line/column), apply the --set overrides to the parsed table, then read every table into
// Scene with type and range checks. Unknown keys are errors so that a typo never falls back
// to a default silently.
#include "scene/load_scene.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <climits>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <optional>
#include <sstream>

#include "scene/default_scene.hpp"
#include "scene/scene_error.hpp"

namespace dem {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string join(const std::vector<std::string>& items, std::string_view separator) {
  std::string text;
  for (std::size_t i = 0; i < items.size(); ++i)
    text += (i ? std::string(separator) : "") + items[i];
  return text;
}

std::string in_quotes(std::string_view s) { return "\"" + std::string(s) + "\""; }

std::string vector_text(const Vec3d& v) { return fmt::format("[{}, {}, {}]", v[0], v[1], v[2]); }

// Type and value of a node, for the "got ..." part of a type error.
std::string describe(const toml::node& n) {
  if (auto* s = n.as_string()) return "a string " + in_quotes(s->get());
  if (auto* i = n.as_integer()) return fmt::format("an integer {}", i->get());
  if (auto* f = n.as_floating_point()) {
    std::string text = fmt::format("{}", f->get());
    if (text.find_first_of(".eni") == std::string::npos) text += ".0";  // 100.0, not 100
    return "a float " + text;
  }
  if (auto* b = n.as_boolean()) return b->get() ? "a boolean true" : "a boolean false";
  if (auto* a = n.as_array()) return fmt::format("an array of {} element(s)", a->size());
  if (n.is_table()) return "a table";
  return "a date/time";
}

// A closed or open interval of finite numbers; text() is the "expected ..." wording.
struct Range {
  double lo = -kInf, hi = kInf;
  bool lo_open = false, hi_open = false;

  bool contains(double v) const {
    return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  std::string text() const {
    if (lo == -kInf && hi == kInf) return "a finite number";
    if (hi == kInf) return fmt::format("a number {} {}", lo_open ? ">" : ">=", lo);
    return fmt::format("a number in {}{}, {}{}", lo_open ? '(' : '[', lo, hi, hi_open ? ')' : ']');
  }
};
constexpr Range kFinite{};
constexpr Range kPositive{0.0, kInf, true, false};
constexpr Range kNonNegative{0.0, kInf, false, false};
constexpr Range kUnitClosed{0.0, 1.0, false, false};    // [0, 1]
constexpr Range kUnitBelowOne{0.0, 1.0, false, true};   // [0, 1)
constexpr Range kUnitOpen{0.0, 1.0, true, true};        // (0, 1)
constexpr Range kUnitAboveZero{0.0, 1.0, true, false};  // (0, 1]

// Reads the keys of one table into Scene fields (a missing key keeps the field's default,
// which is range-checked too). It remembers the keys it was asked for, so that finish()
// can reject the rest and list the allowed ones.
class TableReader {
 public:
  TableReader(const std::string& file, std::string path, const toml::table* table)
      : file_(file), path_(std::move(path)), table_(table) {}

  void number(const char* key, double& out, Range range) {
    const toml::node* n = find(key);
    if (n) {
      if (auto* i = n->as_integer()) {
        out = static_cast<double>(i->get());  // integers are fine where a real is expected
      } else if (auto* f = n->as_floating_point()) {
        out = f->get();
      } else {
        fail(key, range.text(), describe(*n));
      }
    }
    if (!range.contains(out)) fail(key, range.text(), fmt::format("{}", out) + unset_note(n));
  }

  // A real is never accepted for a count: 2.5 steps is a mistake, not a rounding question.
  void integer(const char* key, std::int64_t& out, std::int64_t min) {
    const std::string expected = fmt::format("an integer >= {}", min);
    const toml::node* n = find(key);
    if (n) {
      if (!n->is_integer()) fail(key, expected, describe(*n));
      out = n->as_integer()->get();
    }
    if (out < min) fail(key, expected, fmt::format("{}", out) + unset_note(n));
  }

  // TOML integers are signed 64-bit, so seeds are limited to [0, 2^63).
  void seed(const char* key, std::uint64_t& out) {
    const toml::node* n = find(key);
    if (!n) return;
    auto* i = n->as_integer();
    if (!i || i->get() < 0) fail(key, "an integer >= 0", describe(*n));
    out = static_cast<std::uint64_t>(i->get());
  }

  void choice(const char* key, std::string& out, std::initializer_list<std::string_view> allowed) {
    std::vector<std::string> names;
    for (auto a : allowed) names.push_back(in_quotes(a));
    const std::string expected = "one of " + join(names, ", ");
    const toml::node* n = find(key);
    if (n) {
      if (!n->is_string()) fail(key, expected, describe(*n));
      out = n->as_string()->get();
    }
    if (std::find(allowed.begin(), allowed.end(), out) == allowed.end())
      fail(key, expected, in_quotes(out) + unset_note(n));
  }

  void name(const char* key, std::string& out) {
    const toml::node* n = find(key);
    if (n) {
      if (!n->is_string()) fail(key, "a non-empty string", describe(*n));
      out = n->as_string()->get();
    }
    if (out.empty()) fail(key, "a non-empty string", in_quotes(out) + unset_note(n));
  }

  void vector(const char* key, Vec3d& out) {
    triple(key, out, "an array of 3 finite numbers", [](const toml::node& e, double& v) {
      if (auto* i = e.as_integer())
        v = static_cast<double>(i->get());
      else if (auto* f = e.as_floating_point())
        v = f->get();
      else
        return false;
      return std::isfinite(v);
    });
  }

  void flags(const char* key, std::array<bool, 3>& out) {
    triple(key, out, "an array of 3 booleans", [](const toml::node& e, bool& v) {
      if (!e.is_boolean()) return false;
      v = e.as_boolean()->get();
      return true;
    });
  }

  void counts(const char* key, std::array<int, 3>& out) {
    triple(key, out, "an array of 3 integers >= 1", [](const toml::node& e, int& v) {
      auto* i = e.as_integer();
      if (!i || i->get() < 1 || i->get() > INT_MAX) return false;
      v = static_cast<int>(i->get());
      return true;
    });
  }

  // Rejects every key of the table that no read above asked for. `where` names the table
  // in the message, e.g. "[material]" or "a platen wall".
  void finish(std::string_view where) const {
    if (!table_) return;
    for (auto&& [k, v] : *table_) {
      if (std::find(known_.begin(), known_.end(), k.str()) == known_.end())
        fail(k.str(), fmt::format("a key of {} ({})", where, join(known_, ", ")), "an unknown key");
    }
  }

  [[noreturn]] void fail(std::string_view key, std::string expected, std::string got) const {
    throw SceneError(file_, path_ + "." + std::string(key), std::move(expected), std::move(got));
  }

 private:
  const toml::node* find(const char* key) {
    known_.emplace_back(key);
    return table_ ? table_->get(key) : nullptr;
  }

  static std::string unset_note(const toml::node* n) {
    return n ? "" : " (the default; the key is not set)";
  }

  // Reads an array of exactly 3 elements, each converted (and checked) by `convert`.
  template <class T, class Convert>
  void triple(const char* key, std::array<T, 3>& out, const std::string& expected,
              Convert convert) {
    const toml::node* n = find(key);
    if (!n) return;  // the defaults of all 3-element fields are valid
    auto* a = n->as_array();
    if (!a || a->size() != 3) fail(key, expected, describe(*n));
    std::array<T, 3> v{};
    for (std::size_t i = 0; i < 3; ++i) {
      if (!convert((*a)[i], v[i]))
        fail(key, expected, fmt::format("{} at index {}", describe((*a)[i]), i));
    }
    out = v;
  }

  const std::string& file_;
  std::string path_;
  const toml::table* table_;
  std::vector<std::string> known_;
};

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
  r.name("name", s.name);
  r.choice("protocol", s.protocol, {"compress", "cycle"});
  r.integer("steps", s.steps, 0);
  r.number("time", s.time, kNonNegative);
  r.number("max_axial_strain", s.max_axial_strain, kUnitBelowOne);
  r.integer("history_every", s.history_every, 1);
  r.choice("backend", s.backend, {"default", "serial", "openmp", "cuda"});
  r.seed("seed", s.seed);
  r.finish("[run]");
  if (s.steps == 0 && s.time == 0.0 && s.max_axial_strain == 0.0)
    throw SceneError(
        file, "run",
        "run.steps, run.time or run.max_axial_strain > 0 (the main stage needs an end)",
        "all three are 0");
  return s;
}

MaterialSettings read_material(const std::string& file, const toml::table& root) {
  MaterialSettings s;
  TableReader r(file, "material", section(file, root, "material"));
  r.number("radius", s.radius, kPositive);
  r.number("radius_spread", s.radius_spread, kUnitBelowOne);
  r.number("density", s.density, kPositive);
  r.number("density_scale", s.density_scale, kPositive);
  r.number("kn", s.kn, kPositive);
  r.number("ks", s.ks, kNonNegative);
  r.number("friction", s.friction, kNonNegative);
  r.finish("[material]");
  return s;
}

ContactSettings read_contact(const std::string& file, const toml::table& root) {
  ContactSettings s;
  TableReader r(file, "contact", section(file, root, "contact"));
  r.choice("model", s.model, {"linear"});
  r.choice("stiffness", s.stiffness, {"series", "contact"});
  r.number("normal_damping", s.normal_damping, kUnitClosed);
  r.number("shear_damping", s.shear_damping, kUnitClosed);
  r.finish("[contact]");
  return s;
}

MotionSettings read_motion(const std::string& file, const toml::table& root) {
  MotionSettings s;
  TableReader r(file, "motion", section(file, root, "motion"));
  r.vector("gravity", s.gravity);
  r.number("local_damping", s.local_damping, kUnitBelowOne);
  r.finish("[motion]");
  return s;
}

TimestepSettings read_timestep(const std::string& file, const toml::table& root) {
  TimestepSettings s;
  TableReader r(file, "timestep", section(file, root, "timestep"));
  r.number("safety", s.safety, kUnitAboveZero);
  r.number("fixed", s.fixed, kNonNegative);
  r.integer("update_every", s.update_every, 0);
  r.finish("[timestep]");
  return s;
}

NeighbourSettings read_neighbour(const std::string& file, const toml::table& root) {
  NeighbourSettings s;
  TableReader r(file, "neighbour", section(file, root, "neighbour"));
  r.number("skin", s.skin, kPositive);
  r.finish("[neighbour]");
  return s;
}

DomainSettings read_domain(const std::string& file, const toml::table& root) {
  DomainSettings s;
  TableReader r(file, "domain", section(file, root, "domain"));
  r.flags("periodic", s.periodic);
  r.vector("lo", s.lo);
  r.vector("hi", s.hi);
  r.vector("strain_rate", s.strain_rate);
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
  TableReader r(file, "pack", section(file, root, "pack"));
  r.choice("region", s.region, {"cylinder", "box"});
  r.number("porosity", s.porosity, kUnitOpen);
  r.integer("count", s.count, 0);
  r.number("height", s.height, kPositive);
  r.number("diameter", s.diameter, kPositive);
  r.number("initial_radius_fraction", s.initial_radius_fraction, kUnitAboveZero);
  r.integer("grow_steps", s.grow_steps, 0);
  r.integer("settle_steps", s.settle_steps, 0);
  r.number("local_damping", s.local_damping, kUnitBelowOne);
  r.counts("tile", s.tile);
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

// Platens and cylinders share the common keys; each type has its own motion and shape keys,
// and a key of the other type is rejected rather than ignored.
WallSettings read_wall(const std::string& file, const toml::node& node, std::size_t index) {
  const std::string path = fmt::format("wall[{}]", index);
  if (!node.is_table()) throw SceneError(file, path, "a table ([[wall]] entry)", describe(node));
  WallSettings w;
  TableReader r(file, path, node.as_table());
  r.name("name", w.name);
  r.choice("type", w.type, {"platen", "cylinder"});
  const bool platen = w.type == "platen";
  r.vector("point", w.point);
  if (platen) r.vector("normal", w.normal);  // a cylinder's axis is z
  r.number("radius", w.radius, kPositive);
  if (!platen) r.number("height", w.height, kNonNegative);
  r.number("kn", w.kn, kPositive);
  r.number("ks", w.ks, kNonNegative);
  r.number("friction", w.friction, kNonNegative);
  if (platen) r.vector("velocity", w.velocity);
  if (!platen) r.number("radial_velocity", w.radial_velocity, kFinite);
  r.integer("remove_at_step", w.remove_at_step, -1);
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

std::vector<WallSettings> read_walls(const std::string& file, const toml::table& root) {
  std::vector<WallSettings> walls;
  const toml::node* n = root.get("wall");
  if (!n) return walls;
  auto* array = n->as_array();
  if (!array) throw SceneError(file, "wall", "an array of tables ([[wall]])", describe(*n));
  for (std::size_t i = 0; i < array->size(); ++i) {
    walls.push_back(read_wall(file, (*array)[i], i));
    for (std::size_t j = 0; j < i; ++j) {
      if (walls[j].name == walls[i].name)
        throw SceneError(file, fmt::format("wall[{}].name", i), "a name no other wall uses",
                         fmt::format("{} (also wall[{}])", in_quotes(walls[i].name), j));
    }
  }
  return walls;
}

Scene read_scene(const std::string& file, const toml::table& root) {
  static constexpr std::string_view kTables[] = {
      "run", "material", "contact", "motion", "timestep", "neighbour", "domain", "pack", "wall"};
  for (auto&& [k, v] : root) {
    if (std::find(std::begin(kTables), std::end(kTables), k.str()) == std::end(kTables))
      throw SceneError(file, std::string(k.str()),
                       "a top-level table ([run], [material], [contact], [motion], [timestep], "
                       "[neighbour], [domain], [pack]) or [[wall]]",
                       "an unknown key");
  }
  Scene scene;
  scene.run = read_run(file, root);
  scene.material = read_material(file, root);
  scene.contact = read_contact(file, root);
  scene.motion = read_motion(file, root);
  scene.timestep = read_timestep(file, root);
  scene.neighbour = read_neighbour(file, root);
  scene.domain = read_domain(file, root);
  scene.pack = read_pack(file, root, scene.domain);
  scene.walls = read_walls(file, root);
  return scene;
}

// ------------------------------------------------------------------------------ overrides

struct PathStep {
  std::string name;
  std::optional<std::size_t> index;  // set for `name[N]`
};

bool is_bare_key(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

// "wall[1].velocity" -> {wall, 1}, {velocity}; nullopt when it is not such a path.
std::optional<std::vector<PathStep>> parse_key_path(std::string_view key) {
  std::vector<PathStep> steps;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    std::string_view part = key.substr(start, dot == std::string_view::npos ? dot : dot - start);
    PathStep step;
    const std::size_t bracket = part.find('[');
    step.name = std::string(part.substr(0, bracket));
    if (!is_bare_key(step.name)) return std::nullopt;
    if (bracket != std::string_view::npos) {
      std::string_view digits = part.substr(bracket + 1);
      if (digits.size() < 2 || digits.back() != ']') return std::nullopt;
      digits.remove_suffix(1);
      std::size_t index = 0;
      auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), index);
      if (error != std::errc() || end != digits.data() + digits.size()) return std::nullopt;
      step.index = index;
    }
    steps.push_back(std::move(step));
    if (dot == std::string_view::npos) return steps;
    start = dot + 1;
  }
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

// The value as a TOML value (0.3, [0,0,-0.2], "abc", true) in a one-key table {v = ...};
// text that is not one (abc, out/dir) is taken as a bare string.
toml::table parse_override_value(std::string_view text) {
  try {
    toml::table t = toml::parse("v = " + std::string(text));
    if (t.size() == 1 && t.contains("v")) return t;  // not `1\nw = 2`
  } catch (const toml::parse_error&) {
  }
  toml::table t;
  t.insert("v", std::string(text));
  return t;
}

// Sets `key.path=value` in the parsed document, creating missing tables on the way;
// `name[N]` indexes an array of tables, and N = size appends a new entry.
void apply_override(toml::table& root, const std::string& file, const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos)
    throw SceneError(file, text, "an override key.path=value (e.g. material.friction=0.3)",
                     "no '='");
  const std::string key(trim(std::string_view(text).substr(0, eq)));
  const auto steps = parse_key_path(key);
  if (!steps)
    throw SceneError(file, text, "a key path such as material.friction or wall[1].kn before '='",
                     in_quotes(key));
  toml::table holder = parse_override_value(trim(std::string_view(text).substr(eq + 1)));
  toml::node& value = *holder.get("v");

  toml::table* table = &root;
  std::string path;
  for (std::size_t s = 0; s < steps->size(); ++s) {
    const PathStep& step = (*steps)[s];
    const bool last = s + 1 == steps->size();
    path += (s ? "." : "") + step.name;
    toml::node* node = table->get(step.name);
    if (!step.index) {
      if (last) {
        value.visit([&](auto&& v) { table->insert_or_assign(step.name, std::move(v)); });
        return;
      }
      if (!node) node = &table->insert(step.name, toml::table{}).first->second;
      if (node->is_array())
        throw SceneError(file, path, fmt::format("an index, as in {}[0]", path), describe(*node));
      if (!node->is_table())
        throw SceneError(file, path, "a table to hold " + key, describe(*node));
      table = node->as_table();
      continue;
    }
    if (!node) node = &table->insert(step.name, toml::array{}).first->second;
    toml::array* array = node->as_array();
    if (!array) throw SceneError(file, path, "an array to index", describe(*node));
    const std::size_t i = *step.index, size = array->size();
    if (i > size)
      throw SceneError(file, fmt::format("{}[{}]", path, i),
                       fmt::format("an index in [0, {}] ({} has {} entries; {} appends one)", size,
                                   path, size, size),
                       std::to_string(i));
    path = fmt::format("{}[{}]", path, i);
    if (last) {
      value.visit([&](auto&& v) {
        if (i == size)
          array->push_back(std::move(v));
        else
          array->replace(array->cbegin() + static_cast<std::ptrdiff_t>(i), std::move(v));
      });
      return;
    }
    if (i == size) array->push_back(toml::table{});
    table = (*array)[i].as_table();
    if (!table) throw SceneError(file, path, "a table", describe((*array)[i]));
  }
}

SceneError with_override_note(const SceneError& e, const std::string& override_text) {
  if (e.key == override_text) return e;  // the key already quotes the whole override
  return SceneError(e.file, e.key, e.expected, e.got + " in override " + override_text);
}

// True if `override_text` sets `key` or a table/array that holds it.
bool overrides_key(const std::string& override_text, const std::string& key) {
  const std::size_t eq = override_text.find('=');
  if (eq == std::string::npos) return false;
  const std::string_view path = trim(std::string_view(override_text).substr(0, eq));
  if (!key.starts_with(path)) return false;
  return key.size() == path.size() || key[path.size()] == '.' || key[path.size()] == '[';
}

toml::table parse_document(std::string_view text, const std::string& source) {
  try {
    return toml::parse(text, std::string_view(source));
  } catch (const toml::parse_error& e) {
    throw SceneError(source, "", fmt::format("valid TOML syntax ({})", e.description()), "",
                     static_cast<int>(e.source().begin.line),
                     static_cast<int>(e.source().begin.column));
  }
}

}  // namespace

Scene load_scene_text(std::string_view toml, const std::string& source_name,
                      const std::vector<std::string>& overrides) {
  toml::table root = parse_document(toml, source_name);
  for (const std::string& o : overrides) {
    try {
      apply_override(root, source_name, o);
    } catch (const SceneError& e) {
      throw with_override_note(e, o);
    }
  }
  try {
    Scene scene = read_scene(source_name, root);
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

Scene load_scene_file(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw SceneError(path, "", "a scene file",
                     std::filesystem::exists(path, ec) ? "not a regular file" : "no such file");
  std::ifstream in(path, std::ios::binary);
  if (!in.is_open()) throw SceneError(path, "", "a readable scene file", "no read permission");
  std::ostringstream text;
  text << in.rdbuf();
  return load_scene_text(text.str(), path, overrides);
}

Scene load_default_scene(const std::vector<std::string>& overrides) {
  return load_scene_text(default_scene_toml(), std::string(kEmbeddedDefaultSource), overrides);
}

}  // namespace dem
