// Run-time choice among the Kokkos execution spaces compiled into this build. One dispatch
// per engine call; everything below it is templated on the execution space.
#pragma once

#include <string>
#include <vector>

#include <Kokkos_Core.hpp>

namespace dem {

enum class Backend { Serial, OpenMP, Cuda };

std::string backend_name(Backend b);
Backend parse_backend(const std::string& name);  // "default" -> default_backend()
std::vector<Backend> enabled_backends();
Backend default_backend();
int backend_concurrency(Backend b);

template <class F>
void with_backend(Backend b, F&& f) {
  switch (b) {
#ifdef DEM_BACKEND_SERIAL
    case Backend::Serial:
      f(Kokkos::Serial());
      return;
#endif
#ifdef DEM_BACKEND_OPENMP
    case Backend::OpenMP:
      f(Kokkos::OpenMP());
      return;
#endif
#ifdef DEM_BACKEND_CUDA
    case Backend::Cuda:
      f(Kokkos::Cuda());
      return;
#endif
    default:
      break;
  }
  throw std::runtime_error("backend " + backend_name(b) + " is not compiled into this build");
}

}  // namespace dem
