// The directory a run writes its outputs (history.h5, summary.json) into. Host-only.
#pragma once

#include <string>

namespace dem {

// Creates `dir` and its parents if missing. Throws std::runtime_error, naming the path, if it
// is empty, exists as something other than a directory, cannot be created or is not
// writable; checked up front so a run does not fail at its first output, hours in.
void prepare_run_directory(const std::string& dir);

}  // namespace dem
