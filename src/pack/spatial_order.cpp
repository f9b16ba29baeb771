#include "pack/spatial_order.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace dem {

namespace {

// Spreads the low 21 bits of v so that two zero bits separate consecutive bits.
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffull;
  v = (v | v << 16) & 0x1f0000ff0000ffull;
  v = (v | v << 8) & 0x100f00f00f00f00full;
  v = (v | v << 4) & 0x10c30c30c30c30c3ull;
  v = (v | v << 2) & 0x1249249249249249ull;
  return v;
}

}  // namespace

void sort_spatially(BallInput& balls, double cell) {
  const std::size_t n = balls.x.size();
  if (n < 2 || !(cell > 0)) return;
  Vec3 lo = balls.x[0];
  for (const Vec3& p : balls.x)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]);
  std::vector<std::uint64_t> code(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t c = 0;
    for (int a = 0; a < 3; ++a) {
      const auto q = static_cast<std::uint64_t>(std::floor((balls.x[i][a] - lo[a]) / cell));
      c |= spread_bits(q) << a;
    }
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
