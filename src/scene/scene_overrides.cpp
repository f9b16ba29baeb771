// The `--set key.path=value` overrides (see scene_overrides.hpp).
#include "scene/scene_overrides.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstddef>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "scene/table_reader.hpp"

namespace dem::scene_detail {
namespace {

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

}  // namespace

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

bool overrides_key(const std::string& override_text, const std::string& key) {
  const std::size_t eq = override_text.find('=');
  if (eq == std::string::npos) return false;
  const std::string_view path = trim(std::string_view(override_text).substr(0, eq));
  if (!key.starts_with(path)) return false;
  return key.size() == path.size() || key[path.size()] == '.' || key[path.size()] == '[';
}

}  // namespace dem::scene_detail
