// Damping coefficient of the Hertz-Mindlin law for a restitution coefficient
// (docs/contact-hertz-mindlin.md, "Damping"). The law's normal force is
//   Fn = max(0, 4/3 E* sqrt(R*) U^(3/2) - 2 sqrt(5/6) beta sqrt(Sn m*) Vn),
// with no attraction, so the restitution is not the e of beta = ln e / sqrt(ln^2 e + pi^2)
// (that pair holds only with the pull at separation; without it the rebound is faster,
// 0.550 for 0.5: Thornton, Cummins & Cleary, Powder Technol. 233, 2013). Scaled by
// U0 = (m* v^2 / K)^(2/5) and U0 / v, the impact is s'' = -max(0, s^(3/2) + k s^(1/4) s'),
// s(0) = 0, s'(0) = 1, k = -2 sqrt(5/6) sqrt(3/2) beta: its rebound speed depends on beta
// only (not on speed, size or material), and restitution_beta solves it for beta.
// Host code, run once per law set-up (src/protocol/scene_setup.cpp), kept out of kernels/.
#pragma once

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>

namespace dem {

// Rebound speed / impact speed of the scaled impact with damping k >= 0 (RK4, step 2.5e-4
// of the scaled contact time 3.2: converged to about 1e-6).
inline double hertz_scaled_restitution(double k) {
  const double h = 2.5e-4;
  auto accel = [k](double s, double z) {
    return s <= 0 ? 0.0 : -std::max(0.0, s * std::sqrt(s) + k * std::sqrt(std::sqrt(s)) * z);
  };
  double s = 0, z = 1;
  for (int i = 0; i < 1000000; ++i) {
    const double a1 = accel(s, z);
    const double a2 = accel(s + 0.5 * h * z, z + 0.5 * h * a1);
    const double a3 = accel(s + 0.5 * h * (z + 0.5 * h * a1), z + 0.5 * h * a2);
    const double a4 = accel(s + h * (z + 0.5 * h * a2), z + h * a3);
    s += h / 6 * (z + 2 * (z + 0.5 * h * a1) + 2 * (z + 0.5 * h * a2) + (z + h * a3));
    z += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
    if (z < 0 && (s <= 0 || accel(s, z) >= 0)) return -z;  // released: no force any more
  }
  throw std::logic_error("hertz_scaled_restitution: the scaled impact did not end");
}

// beta (<= 0) whose impact rebounds at e in (0, 1]; 0 for e = 1. Bisection on k, memoised
// (a scene sets up one law per wall).
inline double restitution_beta(double e) {
  if (e >= 1) return 0;
  static std::mutex lock;
  static std::map<double, double> known;
  const std::lock_guard<std::mutex> hold(lock);
  if (auto it = known.find(e); it != known.end()) return it->second;
  double lo = 0, hi = 1;
  while (hertz_scaled_restitution(hi) > e) hi *= 2;
  for (int i = 0; i < 48 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (hertz_scaled_restitution(mid) > e ? lo : hi) = mid;
  }
  const double beta = -0.5 * (lo + hi) / (2 * std::sqrt(5.0 / 6.0) * std::sqrt(1.5));
  known.emplace(e, beta);
  return beta;
}

}  // namespace dem
