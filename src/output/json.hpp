// JSON for summary.json and the other files this engine writes and reads back, on
// nlohmann-json (Debian's nlohmann-json3-dev). ordered_json keeps insertion order, so files
// diff cleanly between runs; doubles are written in their shortest form that reads back bit
// for bit (1.0 stays 1.0, not the integer 1), NaN and inf (not JSON) as null. Host-only.
#pragma once

#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace dem {

using JsonValue = nlohmann::ordered_json;

// The member `key` of an object, or nullptr (also for a value that is not an object).
const JsonValue* json_find(const JsonValue& j, std::string_view key);
// The member at a path of object keys ({"results", "moduli", "poisson"}), or nullptr.
const JsonValue* json_at(const JsonValue& j, std::initializer_list<std::string_view> path);
// The value of a number (integer or floating); nullopt for anything else, null included.
std::optional<double> json_number(const JsonValue& j);
// The text of a string value; nullptr for anything else.
const std::string* json_string(const JsonValue& j);

// indent >= 0: one member per line, indented by that many spaces per level; indent < 0:
// compact, on one line. Bytes that are not UTF-8 (a path given by the user) are written
// as U+FFFD instead of failing the summary.
std::string json_text(const JsonValue& j, int indent = 2);

// Throws std::runtime_error naming the byte offset of the first malformed token.
JsonValue parse_json(std::string_view text);
// parse_json of a whole file; the error names the file.
JsonValue read_json_file(const std::string& path);

// Writes `path`.tmp, syncs it and renames it over `path`: a reader never sees a half file.
void write_json_file_atomically(const std::string& path, const JsonValue& value);
// The same for any text (temporary file, fsync, rename).
void write_text_file_atomically(const std::string& path, const std::string& text);

}  // namespace dem
