// Key tables of docs/scene-reference.md from the scene schema (see scene_reference.hpp).
#include "scene/scene_reference.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>
#include <type_traits>

#include "scene/scene_schema.hpp"

namespace dem {
namespace {

using namespace scene_schema;

// A real as the page writes it: 0.8, 2630.0, 1e7, 9.4e-4 (shortest digits that read back).
std::string doc_real(double v) {
  const double a = std::abs(v);
  if (v != 0 && std::isfinite(v) && (a >= 1e5 || a < 1e-3)) {
    for (int digits = 0; digits < 17; ++digits) {
      std::string s = fmt::format("{:.{}e}", v, digits);
      if (std::stod(s) != v) continue;
      const std::size_t e = s.find('e');
      std::string exponent = s.substr(e + 1);
      const bool negative = exponent[0] == '-';
      exponent.erase(0, exponent.find_first_not_of("+-0"));
      return s.substr(0, e) + (negative ? "e-" : "e") + exponent;
    }
  }
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eni") == std::string::npos) s += ".0";
  return s;
}

std::string ticks(std::string_view s) { return fmt::format("`{}`", s); }

std::string choices_text(const std::vector<std::string_view>& choices) {
  std::string out;
  for (std::string_view c : choices) out += (out.empty() ? "" : ", ") + ticks(c);
  return out;
}

// GCC 12 at -O2 follows the visit of a key's member pointer into the std::string alternative
// also for tables without a string field and warns of a read outside the object there, a
// branch that never runs (read_keys.hpp).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Warray-bounds"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

// The type, default and allowed cells of a key, from its field.
template <class S>
std::array<std::string, 3> field_cells(const Key<S>& key) {
  return std::visit(
      [&](auto member) -> std::array<std::string, 3> {
        const S defaults{};
        const auto& v = defaults.*member;
        using T = std::remove_cvref_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>) {
          return {"real", ticks(doc_real(v)), key.range.allowed()};
        } else if constexpr (std::is_same_v<T, std::optional<double>>) {
          return {"real", "unset", key.range.allowed()};
        } else if constexpr (std::is_same_v<T, std::int64_t> || std::is_same_v<T, int>) {
          const std::int64_t max = std::is_same_v<T, int> && key.max > INT_MAX ? INT_MAX : key.max;
          return {"integer", ticks(fmt::format("{}", v)),
                  max == std::numeric_limits<std::int64_t>::max()
                      ? fmt::format(">= {}", key.min)
                      : fmt::format("[{}, {}]", key.min, max)};
        } else if constexpr (std::is_same_v<T, std::uint64_t>) {
          return {"integer", ticks(fmt::format("{}", v)), ">= 0"};
        } else if constexpr (std::is_same_v<T, std::string>) {
          if (key.choices.empty())
            return {"string", v.empty() ? "(none)" : ticks("\"" + v + "\""), "non-empty"};
          return {"string", v.empty() ? "unset" : ticks("\"" + v + "\""),
                  choices_text(key.choices.values)};
        } else if constexpr (std::is_same_v<T, bool>) {
          return {"boolean", ticks(fmt::format("{}", v)), ""};
        } else if constexpr (std::is_same_v<T, Vec3d>) {
          return {"3 reals", ticks(fmt::format("[{}, {}, {}]", v[0], v[1], v[2])), "finite"};
        } else if constexpr (std::is_same_v<T, std::array<bool, 3>>) {
          return {"3 booleans", ticks(fmt::format("[{}, {}, {}]", v[0], v[1], v[2])), ""};
        } else {
          return {"3 integers", ticks(fmt::format("[{}, {}, {}]", v[0], v[1], v[2])), "each >= 1"};
        }
      },
      key.field);
}

#pragma GCC diagnostic pop

// A markdown cell: a `|` would end it.
std::string cell(std::string_view s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

template <class S>
SceneKeyTable table_of(const TableSchema<S>& schema) {
  bool conditional = false;  // an "applies to" column for keys of one model or wall type
  for (const Key<S>& key : schema.keys)
    conditional =
        conditional || (key.applies != Applies::always && key.applies != Applies::packed &&
                        key.applies != Applies::ball_file);
  std::string md = conditional
                       ? "| key | type | unit | default | applies to | allowed | SPEC | meaning |\n"
                         "|---|---|---|---|---|---|---|---|\n"
                       : "| key | type | unit | default | allowed | SPEC | meaning |\n"
                         "|---|---|---|---|---|---|---|\n";
  for (const Key<S>& key : schema.keys) {
    auto [type, def, allowed] = field_cells(key);
    if (key.required) def = "(none)";
    if (key.default_text) def = key.default_text;
    if (key.allowed_text) allowed = key.allowed_text;
    std::string row =
        fmt::format("| `{}` | {} | {} | {} |", key.name, type, cell(key.unit), cell(def));
    if (conditional) {
      const std::string_view a = applies_text(key.applies);
      row += fmt::format(" {} |", a.empty() ? "any" : a);
    }
    row += fmt::format(" {} | {} | {} |\n", cell(allowed), key.spec ? key.spec : schema.spec,
                       cell(key.meaning ? key.meaning : key.brief));
    md += row;
  }
  return {schema.id, md};
}

constexpr std::string_view kOpen = "<!-- keys: ", kOpenEnd = " -->", kClose = "<!-- /keys -->";

}  // namespace

std::vector<SceneKeyTable> scene_key_tables() {
  return {table_of(run_schema()),       table_of(material_schema()),    table_of(contact_schema()),
          table_of(burgers_schema()),   table_of(burgers_set_schema()), table_of(film_schema()),
          table_of(bond_schema()),      table_of(motion_schema()),      table_of(timestep_schema()),
          table_of(neighbour_schema()), table_of(domain_schema()),      table_of(pack_schema()),
          table_of(ball_schema()),      table_of(prepare_schema()),     table_of(clump_schema()),
          table_of(wall_schema())};
}

std::string with_scene_key_tables(std::string_view page) {
  const std::vector<SceneKeyTable> tables = scene_key_tables();
  std::set<std::string> seen;
  std::string out;
  std::size_t pos = 0;
  while (true) {
    const std::size_t open = page.find(kOpen, pos);
    if (open == std::string_view::npos) break;
    const std::size_t id_end = page.find(kOpenEnd, open);
    const std::size_t body = page.find('\n', open);
    if (id_end == std::string_view::npos || body == std::string_view::npos || id_end > body)
      throw std::invalid_argument("a `<!-- keys: ID -->` line is not closed by ` -->`");
    const std::string id(page.substr(open + kOpen.size(), id_end - open - kOpen.size()));
    const std::size_t close = page.find(kClose, body);
    if (close == std::string_view::npos)
      throw std::invalid_argument(
          fmt::format("the keys block \"{}\" has no `{}` line", id, kClose));
    const auto it = std::find_if(tables.begin(), tables.end(),
                                 [&](const SceneKeyTable& t) { return t.id == id; });
    if (it == tables.end())
      throw std::invalid_argument(
          fmt::format("the keys block \"{}\" names no table of the scene schema", id));
    seen.insert(id);
    out += page.substr(pos, body + 1 - pos);
    out += it->markdown;
    pos = close;
  }
  out += page.substr(pos);
  for (const SceneKeyTable& t : tables)
    if (!seen.count(t.id))
      throw std::invalid_argument(
          fmt::format("no `{}{}{}` block for the table \"{}\"", kOpen, t.id, kOpenEnd, t.id));
  return out;
}

}  // namespace dem
