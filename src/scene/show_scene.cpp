// Scene printing: one `key = value  # unit, meaning` line per key of the scene schema
// (scene_schema.hpp) that applies, in its order, with the values load_scene reads back.
#include "scene/show_scene.hpp"

#include <fmt/format.h>

#include <iterator>
#include <string_view>
#include <type_traits>

#include "scene/scene_schema.hpp"

namespace dem {
namespace {

// Shortest text that reads back to the same double; "20000000" would read back as a TOML
// integer, so integer-valued reals get a ".0" (nan and inf are TOML floats already).
std::string real(double v) {
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eEni") == std::string::npos) s += ".0";
  return s;
}

std::string vec(const Vec3d& v) {
  return fmt::format("[{}, {}, {}]", real(v[0]), real(v[1]), real(v[2]));
}

// A TOML basic string: quotes, backslashes and control characters escaped.
std::string text(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      out += fmt::format("\\u{:04X}", static_cast<unsigned>(u));
    } else {
      out += c;
    }
  }
  return out + "\"";
}

class Printer {
 public:
  void header(std::string_view line) { out_ += fmt::format("\n{}\n", line); }
  // Comments start in one column so that the units read as a table.
  void key(std::string_view name, const std::string& value, std::string_view comment) {
    fmt::format_to(std::back_inserter(out_), "{:<40}  # {}\n", fmt::format("{} = {}", name, value),
                   comment);
  }
  template <class Int>
  void key(std::string_view name, Int value, std::string_view comment) {
    key(name, fmt::format("{}", value), comment);
  }
  void comment(std::string_view line) { out_ += fmt::format("# {}\n", line); }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

// `key = value  # unit, brief` for each key of the schema that applies and is shown (an unset
// optional is not: the loader keeps it unset).
template <class S>
void show_keys(Printer& p, const S& s, const scene_schema::TableSchema<S>& schema,
               const scene_schema::Context& context = {}) {
  for (const scene_schema::Key<S>& key : schema.keys) {
    if (!scene_schema::applies(key.applies, context) || (key.shown && !key.shown(s))) continue;
    const std::string comment =
        *key.brief ? fmt::format("{}, {}", key.unit, key.brief) : std::string(key.unit);
    std::visit(
        [&](auto member) {
          const auto& v = s.*member;
          using T = std::remove_cvref_t<decltype(v)>;
          if constexpr (std::is_same_v<T, double>)
            p.key(key.name, real(v), comment);
          else if constexpr (std::is_same_v<T, std::optional<double>>) {
            if (v) p.key(key.name, real(*v), comment);
          } else if constexpr (std::is_same_v<T, std::string>)
            p.key(key.name, text(v), comment);
          else if constexpr (std::is_same_v<T, bool>)
            p.key(key.name, fmt::format("{}", v), comment);
          else if constexpr (std::is_same_v<T, Vec3d>)
            p.key(key.name, vec(v), comment);
          else if constexpr (std::is_same_v<T, std::array<bool, 3>> ||
                             std::is_same_v<T, std::array<int, 3>>)
            p.key(key.name, fmt::format("[{}, {}, {}]", v[0], v[1], v[2]), comment);
          else
            p.key(key.name, v, comment);  // the integers
        },
        key.field);
  }
}

void show_contact(Printer& p, const ContactSettings& c) {
  p.header("[contact]");
  show_keys(p, c, scene_schema::contact_schema());
  if (c.model == "burgers" || c.model == "burgers-modified") {
    p.header("[contact.burgers]");
    if (c.model == "burgers-modified") show_keys(p, c.burgers, scene_schema::burgers_schema());
    const auto set = [&](const char* name, const BurgersSet& b) {
      p.header(fmt::format("[contact.burgers.{}]", name));
      show_keys(p, b, scene_schema::burgers_set_schema());
    };
    if (c.model == "burgers") set("compression", c.burgers.compression);
    set("tension", c.burgers.tension);
    set("shear", c.burgers.shear);
  }
  p.header("[contact.film]");
  show_keys(p, c.film, scene_schema::film_schema());
}

}  // namespace

std::string show_scene(const Scene& s) {
  Printer p;
  p.comment(fmt::format("Scene from {}, fully resolved: every key, defaults included.",
                        s.source.empty() ? "(unknown source)" : s.source));
  p.comment("Units SI; `# unit, meaning` per key; reference: docs/scene-reference.md.");

  p.header("[run]");
  RunSettings run = s.run;  // an unset precision runs at the build's
  if (run.precision.empty()) run.precision = scene_schema::build_precision();
  show_keys(p, run, scene_schema::run_schema());

  const bool hertz = s.contact.model == "hertz-mindlin";
  p.header("[material]");
  show_keys(p, s.material, scene_schema::material_schema(), {.hertz = hertz});
  show_contact(p, s.contact);
  p.header("[bonds]");
  show_keys(p, s.bonds, scene_schema::bond_schema());
  p.header("[motion]");
  show_keys(p, s.motion, scene_schema::motion_schema());
  p.header("[timestep]");
  show_keys(p, s.timestep, scene_schema::timestep_schema());
  p.header("[neighbour]");
  show_keys(p, s.neighbour, scene_schema::neighbour_schema());
  p.header("[domain]");
  show_keys(p, s.domain, scene_schema::domain_schema());
  const bool ball_file = !s.pack.file.empty();
  if (ball_file || s.balls.empty()) {  // [[ball]] tables have no [pack]
    p.header("[pack]");
    show_keys(p, s.pack, scene_schema::pack_schema(), {.ball_file = ball_file});
  }
  p.header("[prepare]");
  show_keys(p, s.prepare, scene_schema::prepare_schema());
  p.header("[clumps]");
  show_keys(p, s.clumps, scene_schema::clump_schema());
  for (const WallSettings& w : s.walls) {
    p.header("[[wall]]");
    show_keys(p, w, scene_schema::wall_schema(), {.hertz = hertz, .platen = w.type != "cylinder"});
  }
  if (!ball_file)  // a ball file's balls are not printed
    for (const BallSettings& b : s.balls) {
      p.header("[[ball]]");
      show_keys(p, b, scene_schema::ball_schema());
    }
  return p.take();
}

}  // namespace dem
