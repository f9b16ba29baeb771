// TableReader and its message helpers (see table_reader.hpp).
#include "scene/table_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <climits>
#include <limits>
#include <utility>

#include "scene/scene_error.hpp"

namespace dem::scene_detail {

std::string join(const std::vector<std::string>& items, std::string_view separator) {
  std::string text;
  for (std::size_t i = 0; i < items.size(); ++i)
    text += (i ? std::string(separator) : "") + items[i];
  return text;
}

// Appends only: out of line, "\"" + std::string(s) trips GCC 12's false -Wrestrict warning
// (as in scene_error.hpp).
std::string in_quotes(std::string_view s) {
  std::string text;
  text.reserve(s.size() + 2);
  return text.append("\"").append(s).append("\"");
}

std::string vector_text(const Vec3d& v) { return fmt::format("[{}, {}, {}]", v[0], v[1], v[2]); }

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

// ---------------------------------------------------------------------------- TableReader

template <class T, class Convert>
void TableReader::triple(const char* key, std::array<T, 3>& out, const std::string& expected,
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

void TableReader::number(const char* key, double& out, Range range) {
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

void TableReader::optional_number(const char* key, std::optional<double>& out, Range range) {
  if (!has(key)) {
    find(key);  // a known key of the table, for finish()
    return;
  }
  double value = 0;
  number(key, value, range);
  out = value;
}

void TableReader::integer(const char* key, std::int64_t& out, std::int64_t min) {
  integer(key, out, min, std::numeric_limits<std::int64_t>::max());
}

void TableReader::integer(const char* key, std::int64_t& out, std::int64_t min, std::int64_t max) {
  const std::string expected = max == std::numeric_limits<std::int64_t>::max()
                                   ? fmt::format("an integer >= {}", min)
                                   : fmt::format("an integer in [{}, {}]", min, max);
  const toml::node* n = find(key);
  if (n) {
    if (!n->is_integer()) fail(key, expected, describe(*n));
    out = n->as_integer()->get();
  }
  if (out < min || out > max) fail(key, expected, fmt::format("{}", out) + unset_note(n));
}

void TableReader::seed(const char* key, std::uint64_t& out) {
  const toml::node* n = find(key);
  if (!n) return;
  auto* i = n->as_integer();
  if (!i || i->get() < 0) fail(key, "an integer >= 0", describe(*n));
  out = static_cast<std::uint64_t>(i->get());
}

void TableReader::choice(const char* key, std::string& out,
                         const std::vector<std::string_view>& allowed) {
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

void TableReader::optional_choice(const char* key, std::string& out,
                                  const std::vector<std::string_view>& allowed) {
  if (has(key))
    choice(key, out, allowed);
  else
    find(key);  // known, for the list of allowed keys
}

void TableReader::name(const char* key, std::string& out) {
  const toml::node* n = find(key);
  if (n) {
    if (!n->is_string()) fail(key, "a non-empty string", describe(*n));
    out = n->as_string()->get();
  }
  if (out.empty()) fail(key, "a non-empty string", in_quotes(out) + unset_note(n));
}

void TableReader::vector(const char* key, Vec3d& out) {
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

void TableReader::boolean(const char* key, bool& out) {
  const toml::node* n = find(key);
  if (!n) return;
  if (!n->is_boolean()) fail(key, "true or false", describe(*n));
  out = n->as_boolean()->get();
}

const toml::table* TableReader::table(const char* key) {
  const toml::node* n = find(key);
  if (!n) return nullptr;
  if (!n->is_table()) fail(key, fmt::format("a table [{}.{}]", path_, key), describe(*n));
  return n->as_table();
}

void TableReader::flags(const char* key, std::array<bool, 3>& out) {
  triple(key, out, "an array of 3 booleans", [](const toml::node& e, bool& v) {
    if (!e.is_boolean()) return false;
    v = e.as_boolean()->get();
    return true;
  });
}

void TableReader::counts(const char* key, std::array<int, 3>& out) {
  triple(key, out, "an array of 3 integers >= 1", [](const toml::node& e, int& v) {
    auto* i = e.as_integer();
    if (!i || i->get() < 1 || i->get() > INT_MAX) return false;
    v = static_cast<int>(i->get());
    return true;
  });
}

void TableReader::finish(std::string_view where) const {
  if (!table_) return;
  for (auto&& [k, v] : *table_) {
    if (std::find(known_.begin(), known_.end(), k.str()) == known_.end())
      fail(k.str(), fmt::format("a key of {} ({})", where, join(known_, ", ")), "an unknown key");
  }
}

void TableReader::fail(std::string_view key, std::string expected, std::string got) const {
  throw SceneError(file_, path_ + "." + std::string(key), std::move(expected), std::move(got));
}

const toml::node* TableReader::find(const char* key) {
  if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.emplace_back(key);
  return table_ ? table_->get(key) : nullptr;
}

std::string TableReader::unset_note(const toml::node* n) {
  return n ? "" : " (the default; the key is not set)";
}

}  // namespace dem::scene_detail
