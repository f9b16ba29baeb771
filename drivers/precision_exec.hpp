// A scene whose run.precision is not this build's: the whole command continues in the
// sibling executable built with it (src/run/precision.hpp), with the same arguments.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <stdexcept>
#include <string>

#include "run/precision.hpp"

namespace dem::driver {

[[noreturn]] inline void exec_precision(const std::string& precision, char** argv) {
  const std::string binary = precision_binary(precision);  // throws when it is not built
  std::fprintf(stderr, "dem: run.precision = \"%s\": continuing in %s\n", precision.c_str(),
               binary.c_str());
  std::fflush(stdout);
  std::fflush(stderr);
  execv(binary.c_str(), argv);
  throw std::runtime_error("cannot start '" + binary + "'");
}

}  // namespace dem::driver
