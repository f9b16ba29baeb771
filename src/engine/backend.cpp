#include "engine/backend.hpp"

#include <stdexcept>

namespace dem {

std::string backend_name(Backend b) {
  switch (b) {
    case Backend::Serial:
      return "serial";
    case Backend::OpenMP:
      return "openmp";
    case Backend::Cuda:
      return "cuda";
  }
  return "unknown";
}

std::vector<Backend> enabled_backends() {
  std::vector<Backend> out;
#ifdef DEM_BACKEND_SERIAL
  out.push_back(Backend::Serial);
#endif
#ifdef DEM_BACKEND_OPENMP
  out.push_back(Backend::OpenMP);
#endif
#ifdef DEM_BACKEND_CUDA
  out.push_back(Backend::Cuda);
#endif
  return out;
}

Backend default_backend() { return enabled_backends().back(); }

Backend parse_backend(const std::string& name) {
  if (name == "default") return default_backend();
  for (Backend b : enabled_backends())
    if (backend_name(b) == name) return b;
  std::string list;
  for (Backend b : enabled_backends()) list += (list.empty() ? "" : ", ") + backend_name(b);
  throw std::invalid_argument("backend '" + name +
                              "' is not available in this build (expected one of: " + list + ")");
}

int backend_concurrency(Backend b) {
  int c = 1;
  with_backend(b, [&](auto exec) { c = exec.concurrency(); });
  return c;
}

}  // namespace dem
