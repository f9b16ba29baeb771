#include "engine/kokkos_runtime.hpp"

#include <cstdlib>

#include <Kokkos_Core.hpp>

namespace dem {

KokkosRuntime::KokkosRuntime(int threads) {
  // Kokkos' OpenMP backend warns without these; spread threads over cores by default.
  setenv("OMP_PROC_BIND", "spread", 0);
  setenv("OMP_PLACES", "threads", 0);
  // InitializationSettings since Kokkos 3.7; InitArguments is deprecated there, gone in 4.x.
#if KOKKOS_VERSION >= 30700
  Kokkos::InitializationSettings settings;
  if (threads > 0) settings.set_num_threads(threads);
  Kokkos::initialize(settings);
#else
  Kokkos::InitArguments args;
  if (threads > 0) args.num_threads = threads;
  Kokkos::initialize(args);
#endif
}

KokkosRuntime::~KokkosRuntime() { Kokkos::finalize(); }

}  // namespace dem
