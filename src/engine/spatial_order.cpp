#include "engine/spatial_order.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace dem {

void sort_spatially(BallInput& balls, double cell) {
  const std::size_t n = balls.x.size();
  if (n < 2 || !(cell > 0)) return;
  Vec3 lo = balls.x[0], hi = balls.x[0];
  for (const Vec3& p : balls.x)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]), hi[a] = std::max(hi[a], p[a]);
  std::array<std::uint64_t, 3> cells{};
  for (int a = 0; a < 3; ++a)
    cells[a] = static_cast<std::uint64_t>(std::floor((hi[a] - lo[a]) / cell)) + 1;
  std::array<int, 3> axes{0, 1, 2};  // slowest first
  std::stable_sort(axes.begin(), axes.end(), [&](int a, int b) { return cells[a] > cells[b]; });
  std::vector<std::uint64_t> code(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t c = 0;
    for (const int a : axes)
      c = c * cells[a] + static_cast<std::uint64_t>(std::floor((balls.x[i][a] - lo[a]) / cell));
    code[i] = c;
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return code[a] < code[b]; });
  BallInput sorted;
  sorted.x.reserve(n);
  sorted.r.reserve(n);
  for (std::size_t i : order) {
    sorted.x.push_back(balls.x[i]);
    sorted.r.push_back(balls.r[i]);
    if (!balls.v.empty()) sorted.v.push_back(balls.v[i]);
    if (!balls.w.empty()) sorted.w.push_back(balls.w[i]);
  }
  balls = std::move(sorted);
}

}  // namespace dem
