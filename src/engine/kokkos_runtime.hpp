// Kokkos initialisation for the process. threads = 0 keeps Kokkos' default
// (OMP_NUM_THREADS, else all cores).
#pragma once

namespace dem {

class KokkosRuntime {
 public:
  explicit KokkosRuntime(int threads);
  ~KokkosRuntime();
  KokkosRuntime(const KokkosRuntime&) = delete;
  KokkosRuntime& operator=(const KokkosRuntime&) = delete;
};

}  // namespace dem
