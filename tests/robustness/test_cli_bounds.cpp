// Issue 34 defect 7 (and the --threads message of 11): flags out of range are refused with
// a range error, exit 2: --threads above the OpenMP backend's 512-slot thread pool (it
// crashed Kokkos with exit 139), a --checkpoint-every beyond int64 ("stoll", exit 1).
#include <gtest/gtest.h>

#include "engine/kokkos_runtime.hpp"
#include "robustness/robustness_common.hpp"

namespace dem::robustness {
namespace {

TEST(CliBounds, ThreadsAboveTheBackendLimitAreRefused) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"info", "--threads", "600"},
        std::vector<std::string>{"run", e2e::compress_smoke(), "--threads", "1000", "--out",
                                 (e2e::test_dir() / "t").string()}}) {
    const DemResult r = run_dem(args);
    EXPECT_EQ(r.status, 2) << r.describe();
    EXPECT_NE(r.err.find(std::to_string(kMaxHostThreads)), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("179769"), std::string::npos) << r.err;
  }
}

#ifdef DEM_BACKEND_OPENMP
TEST(CliBounds, DefaultThreadCountAboveTheBackendLimitIsRefused) {
  const DemResult r = run_dem({"info"}, {{"OMP_NUM_THREADS", "600"}});
  EXPECT_EQ(r.status, 2) << r.describe();
  EXPECT_NE(r.err.find("--threads"), std::string::npos) << r.err;
}
#endif

TEST(CliBounds, NegativeThreadsMessageHasNoHugeBound) {
  const DemResult r = run_dem({"info", "--threads", "-3"});
  EXPECT_EQ(r.status, 2) << r.describe();
  // The old bound, DBL_MAX, printed in full (309 digits) or as 1.8e308.
  for (const char* huge : {"179769", "e+308", "e308"})
    EXPECT_EQ(r.err.find(huge), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(std::to_string(kMaxHostThreads)), std::string::npos) << r.err;
}

TEST(CliBounds, CheckpointEveryBeyondInt64IsARangeError) {
  const DemResult r =
      run_dem({"run", e2e::compress_smoke(), "--out", (e2e::test_dir() / "c").string(),
               "--checkpoint-every", "99999999999999999999"});
  EXPECT_EQ(r.status, 2) << r.describe();
  EXPECT_NE(r.err.find("--checkpoint-every"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("out of range"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace dem::robustness
