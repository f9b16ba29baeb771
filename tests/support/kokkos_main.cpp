// GoogleTest main that brackets the tests with Kokkos::initialize/finalize.
#include <gtest/gtest.h>

#include <cstdlib>

#include "engine/kokkos_runtime.hpp"

int main(int argc, char** argv) {
  // Inherited by the dem processes the e2e tests start: threads that sleep at a barrier
  // instead of spinning, so two tests side by side (ctest -j2) do not starve each other.
  // (This process's own OpenMP runtime read its environment before main.)
  setenv("OMP_WAIT_POLICY", "passive", 0);
  setenv("OMP_PROC_BIND", "false", 0);
  ::testing::InitGoogleTest(&argc, argv);
  dem::KokkosRuntime runtime(0);
  return RUN_ALL_TESTS();
}
