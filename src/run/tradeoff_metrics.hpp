// Error metrics of `dem tradeoff` (docs/tradeoffs.md): a member's time series against the
// reference member's, and which member of a varied key is the most accurate by default.
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace dem {

// A history column against main-stage time (s, from the stage start).
struct TimeSeries {
  std::vector<double> t, y;
};

// `t` shifted so that the first record is at 0 (a history's time counts from the specimen's
// start, which differs between members that prepare their own).
std::vector<double> time_from_first(std::vector<double> t);

struct SeriesError {
  double relative_l2 = std::numeric_limits<double>::quiet_NaN();   // sqrt(sum e^2 / sum y_ref^2)
  double relative_max = std::numeric_limits<double>::quiet_NaN();  // max|e| / max|y_ref|
  double until = std::numeric_limits<double>::quiet_NaN();         // s, end of the compared span
  std::size_t samples = 0;  // reference samples compared (0: no overlap, errors NaN)
};

// e = y(t) - y_ref(t) on the reference's samples with t >= t_from, up to the earlier end of
// the two series; the member is interpolated linearly between its samples. Both series must
// have increasing times. A reference that is zero over the whole span gives NaN.
SeriesError series_error(const TimeSeries& reference, const TimeSeries& member, double t_from);

// Largest value of `s.y` at t >= t_from (NaN if none).
double peak_after(const TimeSeries& s, double t_from);

// (member - reference) / |reference|; NaN when either is missing or the reference is zero.
double relative_difference(std::optional<double> member, std::optional<double> reference);

// The member of a varied key that is the most accurate when no --reference is given: the
// smallest density scale, timestep fraction, fixed timestep, damping or wall speed; the
// largest specimen (pack.scale, pack.count) and neighbour skin; "double" precision.
// nullopt for a key without a known direction (the caller asks for --reference).
std::optional<std::size_t> most_accurate_member(const std::string& key,
                                                const std::vector<std::string>& values);

}  // namespace dem
