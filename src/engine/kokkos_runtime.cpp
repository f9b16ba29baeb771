#include "engine/kokkos_runtime.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>

#include <Kokkos_Core.hpp>
#if defined(KOKKOS_ENABLE_OPENMP)
#include <omp.h>
#endif

namespace dem {

#if defined(KOKKOS_ENABLE_OPENMP) && KOKKOS_VERSION < 40000
static_assert(Kokkos::Impl::OpenMPExec::MAX_THREAD_COUNT == kMaxHostThreads,
              "kMaxHostThreads must be Kokkos' OpenMP thread pool size");
#endif

KokkosRuntime::KokkosRuntime(int threads) {
  if (threads > kMaxHostThreads)
    throw std::invalid_argument("--threads " + std::to_string(threads) + ": at most " +
                                std::to_string(kMaxHostThreads) +
                                " threads (the OpenMP backend's thread pool)");
#if defined(KOKKOS_ENABLE_OPENMP)
  // The default (OMP_NUM_THREADS, else every core) is bounded alike: no silent clamping.
  if (threads == 0 && omp_get_max_threads() > kMaxHostThreads)
    throw std::invalid_argument(
        "OpenMP would start " + std::to_string(omp_get_max_threads()) +
        " threads (OMP_NUM_THREADS or the core count), more than the backend's " +
        std::to_string(kMaxHostThreads) +
        ": pass --threads N with N <= " + std::to_string(kMaxHostThreads));
#endif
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
