// `extends` (see scene_extends.hpp).
#include "scene/scene_extends.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <system_error>
#include <utility>
#include <vector>

#include "scene/scene_error.hpp"
#include "scene/table_reader.hpp"

namespace dem::scene_detail {
namespace {

constexpr int kMaxDepth = 16;

std::string wall_name(const toml::node& n) {
  const toml::table* t = n.as_table();
  if (!t) return {};
  return t->get_as<std::string>("name") ? **t->get_as<std::string>("name") : std::string();
}

void merge_into(toml::table& base, toml::table& derived);

// [[wall]] by name: a derived wall whose name a base wall has merges into it.
void merge_walls(toml::array& base, toml::array& derived) {
  for (auto& entry : derived) {
    const std::string name = wall_name(entry);
    toml::table* target = nullptr;
    for (auto& b : base)
      if (!name.empty() && wall_name(b) == name) target = b.as_table();
    if (target && entry.is_table())
      merge_into(*target, *entry.as_table());
    else
      entry.visit([&](auto&& v) { base.push_back(std::move(v)); });
  }
}

void merge_into(toml::table& base, toml::table& derived) {
  for (auto&& [key, value] : derived) {
    toml::node* existing = base.get(key);
    if (existing && existing->is_table() && value.is_table()) {
      merge_into(*existing->as_table(), *value.as_table());
    } else if (existing && key.str() == "wall" && existing->is_array() && value.is_array()) {
      merge_walls(*existing->as_array(), *value.as_array());
    } else {
      value.visit([&, k = key](auto&& v) { base.insert_or_assign(k, std::move(v)); });
    }
  }
}

}  // namespace

std::string read_scene_text(const std::filesystem::path& path, const std::string& file,
                            const std::string& key) {
  const std::string what = "a readable scene file";
  std::ifstream in(path, std::ios::binary);
  if (!in.is_open())
    throw SceneError(
        file, key, what,
        fmt::format("{} (cannot be opened: {})", in_quotes(path.string()), std::strerror(errno)));
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad())
    throw SceneError(
        file, key, what,
        fmt::format("{} (read error: {})", in_quotes(path.string()), std::strerror(errno)));
  return text;
}

namespace {

toml::table read_base(const std::filesystem::path& base, const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(base, ec))
    throw SceneError(file.string(), "extends", "the path of a scene file, relative to this file",
                     fmt::format("{} ({})", in_quotes(base.string()), "no such file"));
  return parse_document(read_scene_text(base, file.string(), "extends"), base.string());
}

void resolve(toml::table& root, const std::filesystem::path& file,
             std::vector<std::filesystem::path>& chain) {
  const toml::node* node = root.get("extends");
  if (!node) return;
  if (!node->is_string())
    throw SceneError(file.string(), "extends", "a string: the path of a base scene file",
                     describe(*node));
  const std::filesystem::path base =
      std::filesystem::weakly_canonical(file.parent_path() / **node->as_string());
  for (const auto& seen : chain)
    if (seen == base)
      throw SceneError(file.string(), "extends", "a base scene that does not extend this one",
                       in_quotes(base.string()) + " (a cycle)");
  if (static_cast<int>(chain.size()) >= kMaxDepth)
    throw SceneError(file.string(), "extends",
                     fmt::format("a chain of at most {} base scenes", kMaxDepth), "a longer one");
  chain.push_back(base);
  toml::table merged = read_base(base, file);
  resolve(merged, base, chain);
  root.erase("extends");
  merge_into(merged, root);
  root = std::move(merged);
}

}  // namespace

toml::table parse_document(std::string_view text, const std::string& source) {
  try {
    return toml::parse(text, std::string_view(source));
  } catch (const toml::parse_error& e) {
    throw SceneError(source, "", fmt::format("valid TOML syntax ({})", e.description()), "",
                     static_cast<int>(e.source().begin.line),
                     static_cast<int>(e.source().begin.column));
  }
}

void resolve_extends(toml::table& root, const std::filesystem::path& file) {
  std::vector<std::filesystem::path> chain{std::filesystem::weakly_canonical(file)};
  resolve(root, file, chain);
}

void reject_extends(const toml::table& root, const std::string& source) {
  if (root.contains("extends"))
    throw SceneError(source, "extends",
                     "no `extends` outside a scene file (it names a file "
                     "relative to the scene's own folder)");
}

}  // namespace dem::scene_detail
