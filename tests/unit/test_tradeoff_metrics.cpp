// `dem tradeoff` metrics (src/run/tradeoff_metrics.hpp): time-series errors against a
// reference sampled at other times, and the default most-accurate member of each key.
#include <gtest/gtest.h>

#include <cmath>

#include "run/tradeoff_metrics.hpp"

namespace dem {
namespace {

TimeSeries sampled(double t_end, int n, double (*f)(double)) {
  TimeSeries s;
  for (int k = 0; k <= n; ++k) {
    const double t = t_end * k / n;
    s.t.push_back(t);
    s.y.push_back(f(t));
  }
  return s;
}

TEST(TradeoffMetrics, IdenticalSeriesHaveNoError) {
  const TimeSeries r = sampled(2.0, 40, [](double t) { return -0.01 * std::sqrt(t); });
  const SeriesError e = series_error(r, r, 0.2);
  EXPECT_EQ(e.relative_l2, 0.0);
  EXPECT_EQ(e.relative_max, 0.0);
  EXPECT_EQ(e.samples, 37u);  // t = 0.2, 0.25, ..., 2.0
  EXPECT_DOUBLE_EQ(e.until, 2.0);
}

TEST(TradeoffMetrics, AScaledSeriesHasItsScaleAsError) {
  const TimeSeries r = sampled(2.0, 40, [](double t) { return -0.01 * (1 + t); });
  const TimeSeries m = sampled(2.0, 40, [](double t) { return -0.0101 * (1 + t); });
  const SeriesError e = series_error(r, m, 0.0);
  EXPECT_NEAR(e.relative_l2, 0.01, 1e-12);
  EXPECT_NEAR(e.relative_max, 0.01, 1e-12);
}

// A member recorded at other times is interpolated linearly: exact for a linear signal.
TEST(TradeoffMetrics, MemberSampledAtOtherTimesIsInterpolated) {
  const TimeSeries r = sampled(2.0, 40, [](double t) { return 3e-3 * t; });
  const TimeSeries m = sampled(1.5, 7, [](double t) { return 3e-3 * t; });
  const SeriesError e = series_error(r, m, 0.5);
  EXPECT_NEAR(e.relative_l2, 0.0, 1e-14);
  EXPECT_DOUBLE_EQ(e.until, 1.5);  // the member stopped earlier: compared up to its end
  EXPECT_EQ(e.samples, 21u);       // 0.5 ... 1.5 in steps of 0.05
  // An offset of 1e-4 against a largest reference value of 4.5e-3.
  const TimeSeries off = sampled(1.5, 7, [](double t) { return 3e-3 * t + 1e-4; });
  EXPECT_NEAR(series_error(r, off, 0.5).relative_max, 1e-4 / 4.5e-3, 1e-12);
}

// The transient window and a member that never overlaps it.
TEST(TradeoffMetrics, ErrorsBeforeTheTransientEndAreLeftOut) {
  const TimeSeries r = sampled(1.0, 10, [](double t) { return 1.0 + t; });
  TimeSeries m = r;
  m.y[0] = 100.0;  // a start-up spike at t = 0
  EXPECT_GT(series_error(r, m, 0.0).relative_max, 1.0);
  EXPECT_EQ(series_error(r, m, 0.05).relative_max, 0.0);
  const SeriesError none = series_error(r, m, 5.0);
  EXPECT_EQ(none.samples, 0u);
  EXPECT_TRUE(std::isnan(none.relative_l2));
  EXPECT_TRUE(std::isnan(series_error(r, TimeSeries{}, 0.0).relative_l2));
  EXPECT_DOUBLE_EQ(peak_after(m, 0.0), 100.0);
  EXPECT_DOUBLE_EQ(peak_after(m, 0.05), 2.0);
  EXPECT_TRUE(std::isnan(peak_after(m, 5.0)));
}

// Members that prepared their own specimen start their main stage at other times.
TEST(TradeoffMetrics, TimeCountsFromTheFirstRecord) {
  const std::vector<double> t = time_from_first({0.625, 0.75, 1.0});
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0], 0.0);
  EXPECT_EQ(t[1], 0.125);
  EXPECT_EQ(t[2], 0.375);
  EXPECT_TRUE(time_from_first({}).empty());
}

TEST(TradeoffMetrics, RelativeDifferenceNeedsBothValues) {
  EXPECT_NEAR(relative_difference(1.1, 1.0), 0.1, 1e-15);
  EXPECT_NEAR(relative_difference(-0.9, -1.0), 0.1, 1e-15);
  EXPECT_TRUE(std::isnan(relative_difference(std::nullopt, 1.0)));
  EXPECT_TRUE(std::isnan(relative_difference(1.0, 0.0)));
}

TEST(TradeoffMetrics, MostAccurateMemberByKey) {
  EXPECT_EQ(most_accurate_member("material.density_scale", {"1e4", "1e0", "1e2"}), 1u);
  EXPECT_EQ(most_accurate_member("timestep.safety", {"0.9", "0.5", "0.05"}), 2u);
  EXPECT_EQ(most_accurate_member("motion.local_damping", {"0.7", "0.0"}), 1u);
  EXPECT_EQ(most_accurate_member("pack.scale", {"0.5", "2.0", "1.0"}), 1u);
  EXPECT_EQ(most_accurate_member("pack.count", {"300", "3000"}), 1u);
  EXPECT_EQ(most_accurate_member("neighbour.skin", {"0.05", "0.4", "0.1"}), 1u);
  EXPECT_EQ(most_accurate_member("wall[1].velocity", {"[0.0, 0.0, -1.0]", "[0,0,-0.05]"}), 1u);
  EXPECT_EQ(most_accurate_member("run.precision", {"\"float\"", "\"double\""}), 1u);
  EXPECT_EQ(most_accurate_member("material.friction", {"0.3", "0.6"}), std::nullopt);
  EXPECT_EQ(most_accurate_member("timestep.safety", {"0.5", "fast"}), std::nullopt);
}

}  // namespace
}  // namespace dem
