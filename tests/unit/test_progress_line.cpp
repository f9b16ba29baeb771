// The main stage's progress line (run/stage_outputs.hpp): its rate and time left come from
// the piece of the run this process ran, also after a --resume.
#include <gtest/gtest.h>

#include <string>

#include "run/stage_outputs.hpp"

namespace dem {
namespace {

// In one go: 10 s of 30 s (or 100,000 of 300,000 steps) in 20 s of wall time. Resumed at
// 20 s (200,000 steps), then 10 s more in 100,000 steps and 20 s of wall time: 5000 steps/s
// and 40 s left, not the 15,000 steps/s and 13 s that the whole stage's steps over this
// process's wall time would give.
TEST(ProgressLine, RateAndTimeLeftComeFromThisPieceOfTheRun) {
  const MainStageProgress one{10.0, 100000, -0.01, 20.0, 100000, 10.0};
  const MainStageProgress resumed{30.0, 300000, -0.02, 20.0, 100000, 10.0};
  const std::string at_10 = "  main stage: t = 10 s, step 100000, axial strain -0.01, ";
  const std::string at_30 = "  main stage: t = 30 s, step 300000, axial strain -0.02, ";
  const std::string rate_and_left = "5000 steps/s, about 40 s left";
  EXPECT_EQ(progress_line(one, 30.0, 0), at_10 + rate_and_left) << "run.time";
  EXPECT_EQ(progress_line(one, 0.0, 300000), at_10 + rate_and_left) << "run.steps";
  EXPECT_EQ(progress_line(resumed, 50.0, 0), at_30 + rate_and_left) << "resumed, run.time";
  EXPECT_EQ(progress_line(resumed, 0.0, 500000), at_30 + rate_and_left) << "resumed, run.steps";
}

// A run that also stops on a strain says that the time left to run.time / run.steps is an
// upper bound, and shows the sample's distortional strain where the gauges read it.
TEST(ProgressLine, StrainStopMakesTheTimeLeftAnUpperBoundAndEIsShown) {
  MainStageProgress p{10.0, 100000, -0.01, 20.0, 100000, 10.0};
  p.distortional = -0.0125;
  EXPECT_EQ(progress_line(p, 30.0, 0, true),
            "  main stage: t = 10 s, step 100000, axial strain -0.01, E -0.0125, 5000 steps/s, at "
            "most about 40 s left (a strain stop may come first)");
  p.distortional.reset();
  EXPECT_EQ(progress_line(p, 0.0, 0, true),
            "  main stage: t = 10 s, step 100000, axial strain -0.01, 5000 steps/s");
}

}  // namespace
}  // namespace dem
