// GoogleTest main that brackets the tests with Kokkos::initialize/finalize.
#include <gtest/gtest.h>

#include "engine/kokkos_runtime.hpp"

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  dem::KokkosRuntime runtime(0);
  return RUN_ALL_TESTS();
}
