// Kokkos initialisation for the process. threads = 0 keeps Kokkos' default
// (OMP_NUM_THREADS, else all cores); threads above kMaxHostThreads throw
// std::invalid_argument.
#pragma once

namespace dem {

// Most threads a host backend runs: Kokkos' OpenMP backend keeps a fixed array of 512
// thread-team slots (Kokkos::Impl::OpenMPExec::MAX_THREAD_COUNT in Kokkos 3.x,
// OpenMPInternal's in 4.x) and overruns it above that (a crash in Kokkos::initialize).
constexpr int kMaxHostThreads = 512;

class KokkosRuntime {
 public:
  explicit KokkosRuntime(int threads);
  ~KokkosRuntime();
  KokkosRuntime(const KokkosRuntime&) = delete;
  KokkosRuntime& operator=(const KokkosRuntime&) = delete;
};

}  // namespace dem
