// The stability guard (src/protocol/stability_guard.hpp): dt K/C of the Burgers elements,
// and what a tripped check does in "stop" and "warn" mode.
#include <gtest/gtest.h>

#include "protocol/stability_guard.hpp"

namespace dem {
namespace {

TEST(StabilityGuard, BurgersStepRatiosAreDtKOverCLargestFirst) {
  Scene s;
  s.contact.model = "burgers-modified";
  s.contact.burgers.tension = {3.6e5, 2.4e6, 9e4, 2.4e6, true};
  s.contact.burgers.shear = {1.2e5, 8e5, 3e4, 4e4, true};
  const double dt = 1e-4;
  const std::vector<BurgersStepRatio> r = burgers_step_ratios(s, dt);
  ASSERT_EQ(r.size(), 4u);  // no compression table for the modified model
  EXPECT_EQ(r[0].element, "contact.burgers.shear kk/ck (Kelvin)");
  EXPECT_DOUBLE_EQ(r[0].ratio, dt * 3e4 / 4e4);
  for (std::size_t k = 1; k < r.size(); ++k) EXPECT_GE(r[k - 1].ratio, r[k].ratio);
  s.contact.model = "burgers";
  s.contact.burgers.compression = {1e6, 1e3, 1e6, 1e7, true};
  const std::vector<BurgersStepRatio> d = burgers_step_ratios(s, dt);
  ASSERT_EQ(d.size(), 6u);
  EXPECT_EQ(d[0].element, "contact.burgers.compression km/cm (Maxwell)");
  EXPECT_DOUBLE_EQ(d[0].ratio, dt * 1e6 / 1e3);
  s.contact.model = "linear";
  EXPECT_TRUE(burgers_step_ratios(s, dt).empty());
}

TEST(StabilityGuard, StopThrowsAndWarnKeepsOneWarningPerCheck) {
  RunSettings run;
  StabilityGuard stop(run);
  EXPECT_THROW(stop.trip("overlap", "overlap beyond ..."), UnstableRun);
  run.guard = "warn";
  StabilityGuard warn(run);
  EXPECT_NO_THROW(warn.trip("overlap", "first"));
  EXPECT_NO_THROW(warn.trip("overlap", "second"));
  EXPECT_NO_THROW(warn.trip("timestep", "third"));
  ASSERT_EQ(warn.warnings().size(), 2u);
  EXPECT_EQ(warn.warnings()[0], "first");
  EXPECT_EQ(warn.warnings()[1], "third");
}

}  // namespace
}  // namespace dem
