// TableReader: reads one TOML table of a scene into Scene fields with type and range checks,
// and rejects the keys it was not asked for (docs/scene-reference.md); read_keys.hpp drives it
// from the scene schema. Internal to scene loading (load_scene.cpp, scene_overrides.cpp); not
// part of the public scene API.
#pragma once

#include <toml++/toml.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "scene/key_range.hpp"
#include "scene/scene.hpp"

namespace dem::scene_detail {

std::string join(const std::vector<std::string>& items, std::string_view separator);

std::string in_quotes(std::string_view s);

std::string vector_text(const Vec3d& v);

// Type and value of a node, for the "got ..." part of a type error.
std::string describe(const toml::node& n);

// Reads the keys of one table into Scene fields (a missing key keeps the field's default,
// which is range-checked too). It remembers the keys it was asked for, so that finish()
// can reject the rest and list the allowed ones.
class TableReader {
 public:
  TableReader(const std::string& file, std::string path, const toml::table* table)
      : file_(file), path_(std::move(path)), table_(table) {}

  void number(const char* key, double& out, Range range);
  // A key without a default: left unset when absent, range-checked when present.
  void optional_number(const char* key, std::optional<double>& out, Range range);

  // A real is never accepted for a count: 2.5 steps is a mistake, not a rounding question.
  void integer(const char* key, std::int64_t& out, std::int64_t min);
  // The same within [min, max]: for counts held in an int, or bounded by what they size.
  void integer(const char* key, std::int64_t& out, std::int64_t min, std::int64_t max);

  // TOML integers are signed 64-bit, so seeds are limited to [0, 2^63).
  void seed(const char* key, std::uint64_t& out);

  void choice(const char* key, std::string& out, const std::vector<std::string_view>& allowed);
  // A choice without a default: left empty when absent, checked when present.
  void optional_choice(const char* key, std::string& out,
                       const std::vector<std::string_view>& allowed);

  void name(const char* key, std::string& out);

  void boolean(const char* key, bool& out);

  // A nested table (nullptr when absent); its keys are read by a TableReader of its own.
  const toml::table* table(const char* key);

  // Whether the key is set in the table (without reading it).
  bool has(const char* key) const { return table_ && table_->get(key); }

  void vector(const char* key, Vec3d& out);

  void flags(const char* key, std::array<bool, 3>& out);

  void counts(const char* key, std::array<int, 3>& out);

  // Rejects every key of the table that no read above asked for. `where` names the table
  // in the message, e.g. "[material]" or "a platen wall".
  void finish(std::string_view where) const;

  [[noreturn]] void fail(std::string_view key, std::string expected, std::string got) const;

 private:
  const toml::node* find(const char* key);

  static std::string unset_note(const toml::node* n);

  // Reads an array of exactly 3 elements, each converted (and checked) by `convert`.
  // Defined in table_reader.cpp, the only place it is used.
  template <class T, class Convert>
  void triple(const char* key, std::array<T, 3>& out, const std::string& expected, Convert convert);

  const std::string& file_;
  std::string path_;
  const toml::table* table_;
  std::vector<std::string> known_;
};

}  // namespace dem::scene_detail
