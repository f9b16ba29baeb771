// Reads back the JSON this engine writes (summary.json of a run that another `dem` process
// made, e.g. the float engine of run.precision = "float"): objects, arrays, strings with the
// escapes json_writer emits, numbers, true/false/null. Host-only.
#pragma once

#include <string>
#include <string_view>

#include "output/json_writer.hpp"

namespace dem {

// Throws std::runtime_error naming the byte offset of the first malformed token.
JsonValue parse_json(std::string_view text);
// parse_json of a whole file; the error names the file.
JsonValue read_json_file(const std::string& path);

}  // namespace dem
