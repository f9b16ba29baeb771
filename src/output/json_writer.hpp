// A tiny JSON value (null, bool, int64, double, string, array, object) for summary.json.
// Objects keep insertion order so files diff cleanly between runs; doubles are written with
// 17 significant digits so they read back bit for bit, and NaN/inf (not JSON) as null.
// Read back by output/json_reader.hpp (summaries of runs made by another process). Host-only.
#pragma once

#include <concepts>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace dem {

class JsonValue {
 public:
  using Array = std::vector<JsonValue>;
  using Object = std::vector<std::pair<std::string, JsonValue>>;

  JsonValue() = default;  // null
  JsonValue(std::nullptr_t) {}
  JsonValue(bool b) : v_(b) {}
  // Any integer but bool; unsigned values above INT64_MAX throw std::out_of_range.
  template <std::integral T>
  requires(!std::same_as<T, bool>) JsonValue(T i) : v_(to_int64(i)) {}
  JsonValue(double d) : v_(d) {}
  JsonValue(float f) : v_(static_cast<double>(f)) {}
  JsonValue(const char* s) : v_(std::string(s)) {}
  JsonValue(std::string_view s) : v_(std::string(s)) {}
  JsonValue(std::string s) : v_(std::move(s)) {}
  JsonValue(Array a) : v_(std::move(a)) {}
  JsonValue(Object o) : v_(std::move(o)) {}

  static JsonValue array() { return JsonValue(Array{}); }
  static JsonValue object() { return JsonValue(Object{}); }
  // JSON text written back verbatim (a value dumped earlier, e.g. kept in a checkpoint).
  static JsonValue raw(std::string json) { return JsonValue(Raw{std::move(json)}); }

  bool is_null() const { return std::holds_alternative<std::nullptr_t>(v_); }
  bool is_array() const { return std::holds_alternative<Array>(v_); }
  bool is_object() const { return std::holds_alternative<Object>(v_); }

  // Object member, appended (as null) if missing; a null value becomes an empty object first.
  JsonValue& operator[](std::string_view key);
  // Object member or nullptr (also for a non-object).
  const JsonValue* find(std::string_view key) const;
  // Appends to an array; a null value becomes an empty array first.
  void push_back(JsonValue value);
  // Throws std::logic_error when this is not an object/array.
  const Object& as_object() const;
  const Array& as_array() const;
  // The value of a number (int64 or double); nullopt for anything else, null included.
  std::optional<double> number() const;
  // The text of a string value; nullptr for anything else.
  const std::string* string() const { return std::get_if<std::string>(&v_); }

  // indent >= 0: one member per line, indented by that many spaces per level;
  // indent < 0: compact, on one line.
  std::string dump(int indent = 2) const;

 private:
  template <class T>
  static std::int64_t to_int64(T i);
  [[noreturn]] static void throw_out_of_range();
  void dump_to(std::string& out, int indent, int depth) const;

  struct Raw {
    std::string json;
  };
  explicit JsonValue(Raw r) : v_(std::move(r)) {}
  std::variant<std::nullptr_t, bool, std::int64_t, double, std::string, Array, Object, Raw> v_{
      nullptr};
};

// The member at a path of object keys ({"results", "moduli", "poisson"}), or nullptr.
const JsonValue* json_at(const JsonValue& j, std::initializer_list<std::string_view> path);

// Writes `path`.tmp, syncs it and renames it over `path`: a reader never sees a half file.
void write_json_file_atomically(const std::string& path, const JsonValue& value);
// The same for any text (temporary file, fsync, rename).
void write_text_file_atomically(const std::string& path, const std::string& text);

template <class T>
std::int64_t JsonValue::to_int64(T i) {
  if constexpr (std::is_unsigned_v<T> && sizeof(T) >= sizeof(std::int64_t)) {
    if (i > static_cast<T>(std::numeric_limits<std::int64_t>::max())) throw_out_of_range();
  }
  return static_cast<std::int64_t>(i);
}

}  // namespace dem
