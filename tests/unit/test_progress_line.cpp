// The main stage's progress line (run/stage_outputs.hpp): its rate and time left come from
// the piece of the run this process ran, also after a --resume.
#include <gtest/gtest.h>

#include "run/stage_outputs.hpp"

namespace dem {
namespace {

TEST(ProgressLine, RateAndTimeLeftOfARunInOneGo) {
  // 10 s of 30 s simulated in 100,000 steps and 20 s of wall time.
  const MainStageProgress p{10.0, 100000, -0.01, 20.0, 100000, 10.0};
  EXPECT_EQ(
      progress_line(p, 30.0, 0),
      "  main stage: t = 10 s, step 100000, axial strain -0.01, 5000 steps/s, about 40 s left");
  EXPECT_EQ(
      progress_line(p, 0.0, 300000),
      "  main stage: t = 10 s, step 100000, axial strain -0.01, 5000 steps/s, about 40 s left");
}

// A run resumed at 20 s (200,000 steps) that has run 10 s more in 100,000 steps and 20 s of
// wall time: 5000 steps/s and 40 s left, not the 15,000 steps/s and 13 s that the whole
// stage's steps over this process's wall time would give.
TEST(ProgressLine, ARunResumedCountsOnlyItsOwnPiece) {
  const MainStageProgress p{30.0, 300000, -0.02, 20.0, 100000, 10.0};
  EXPECT_EQ(
      progress_line(p, 50.0, 0),
      "  main stage: t = 30 s, step 300000, axial strain -0.02, 5000 steps/s, about 40 s left");
  EXPECT_EQ(
      progress_line(p, 0.0, 500000),
      "  main stage: t = 30 s, step 300000, axial strain -0.02, 5000 steps/s, about 40 s left");
}

}  // namespace
}  // namespace dem
