#include "run/tradeoff_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace dem {

namespace {

double interpolate(const TimeSeries& s, double t) {
  const auto hi = std::lower_bound(s.t.begin(), s.t.end(), t);
  if (hi == s.t.begin()) return s.y.front();
  if (hi == s.t.end()) return s.y.back();
  const std::size_t k = static_cast<std::size_t>(hi - s.t.begin());
  if (*hi == t)
    return s.y[k];  // a shared sample time: exact, so a member equal to the reference has no error
  const double t0 = s.t[k - 1], t1 = s.t[k];
  const double w = t1 > t0 ? (t - t0) / (t1 - t0) : 1.0;
  return s.y[k - 1] + w * (s.y[k] - s.y[k - 1]);
}

// The magnitude a value of the key stands for: a number, or the length of a [x, y, z] vector.
std::optional<double> magnitude(const std::string& value) {
  std::vector<double> parts;
  const char* p = value.c_str();
  while (*p) {
    if (*p == '[' || *p == ']' || *p == ',' || *p == ' ') {
      ++p;
      continue;
    }
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    if (end == p) return std::nullopt;
    parts.push_back(v);
    p = end;
  }
  if (parts.empty()) return std::nullopt;
  double sq = 0;
  for (double v : parts) sq += v * v;
  return std::sqrt(sq);
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

std::vector<double> time_from_first(std::vector<double> t) {
  const double t0 = t.empty() ? 0.0 : t.front();
  for (double& x : t) x -= t0;
  return t;
}

SeriesError series_error(const TimeSeries& ref, const TimeSeries& m, double t_from) {
  SeriesError e;
  if (ref.t.empty() || m.t.empty()) return e;
  const double t_end = std::min(ref.t.back(), m.t.back());
  double sum_e2 = 0, sum_r2 = 0, max_e = 0, max_r = 0;
  for (std::size_t k = 0; k < ref.t.size(); ++k) {
    const double t = ref.t[k];
    if (t < t_from || t > t_end) continue;
    const double d = interpolate(m, t) - ref.y[k];
    sum_e2 += d * d;
    sum_r2 += ref.y[k] * ref.y[k];
    max_e = std::max(max_e, std::abs(d));
    max_r = std::max(max_r, std::abs(ref.y[k]));
    e.until = t;
    ++e.samples;
  }
  if (e.samples == 0 || sum_r2 == 0) return e;
  e.relative_l2 = std::sqrt(sum_e2 / sum_r2);
  e.relative_max = max_e / max_r;
  return e;
}

double peak_after(const TimeSeries& s, double t_from) {
  double peak = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < s.t.size(); ++k)
    if (s.t[k] >= t_from && !(s.y[k] <= peak)) peak = s.y[k];
  return peak;
}

double relative_difference(std::optional<double> member, std::optional<double> reference) {
  if (!member || !reference || *reference == 0) return std::numeric_limits<double>::quiet_NaN();
  return (*member - *reference) / std::abs(*reference);
}

std::optional<std::size_t> most_accurate_member(const std::string& key,
                                                const std::vector<std::string>& values) {
  if (values.empty()) return std::nullopt;
  if (key == "run.precision") {
    for (std::size_t k = 0; k < values.size(); ++k)
      if (values[k] == "\"double\"") return k;
    return std::nullopt;
  }
  static const std::vector<std::string> smallest = {
      "material.density_scale", "timestep.safety",        "timestep.fixed",
      "motion.local_damping",   "contact.normal_damping", "contact.shear_damping"};
  static const std::vector<std::string> largest = {"pack.scale", "pack.count", "neighbour.skin"};
  const bool wall_speed = key.rfind("wall[", 0) == 0 &&
                          (ends_with(key, "].velocity") || ends_with(key, "].radial_velocity"));
  const bool small =
      wall_speed || std::find(smallest.begin(), smallest.end(), key) != smallest.end();
  const bool large = std::find(largest.begin(), largest.end(), key) != largest.end();
  if (!small && !large) return std::nullopt;
  std::optional<std::size_t> best;
  double best_value = 0;
  for (std::size_t k = 0; k < values.size(); ++k) {
    const std::optional<double> v = magnitude(values[k]);
    if (!v) return std::nullopt;
    if (!best || (small ? *v < best_value : *v > best_value)) {
      best = k;
      best_value = *v;
    }
  }
  return best;
}

}  // namespace dem
