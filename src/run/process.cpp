#include "run/process.hpp"

#include <fmt/format.h>

#include "engine/backend.hpp"
#include "kernels/types.hpp"
#include "run/run_scene.hpp"

namespace dem {

std::string engine_info() {
  std::string out = fmt::format("asphalt-dem {}\nKokkos {}\n", engine_version(), kokkos_version());
  std::string names;
  for (Backend b : enabled_backends()) names += (names.empty() ? "" : ", ") + backend_name(b);
  out += fmt::format("backends: {} (default {})\n", names, backend_name(default_backend()));
  for (Backend b : enabled_backends())
    out += fmt::format("  {}: {} thread(s)\n", backend_name(b), backend_concurrency(b));
  out += fmt::format("precision: {}\n", sizeof(Real) == 8 ? "double" : "float");
  return out;
}

}  // namespace dem
