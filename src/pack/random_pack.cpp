#include "pack/random_pack.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "engine/spatial_order.hpp"
#include "pack/rng.hpp"

namespace dem {

double PackRegion::volume() const {
  if (cylinder) return std::numbers::pi * radius * radius * height;
  return (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
}

std::int64_t ball_count_for_porosity(double volume, double porosity, double radius) {
  return std::llround(3.0 * volume * (1.0 - porosity) /
                      (4.0 * std::numbers::pi * radius * radius * radius));
}

namespace {

// Hash grid of placed balls for the overlap test. In a periodic box each axis has a whole
// number of cells so that cell indices wrap exactly.
class PlacementGrid {
 public:
  PlacementGrid(double min_cell, const PackRegion& region) : region_(region) {
    for (int a = 0; a < 3; ++a) {
      cell_[a] = min_cell;
      n_[a] = 0;
      if (!region.cylinder) {
        const double len = region.hi[a] - region.lo[a];
        n_[a] = std::max(1L, static_cast<long>(std::floor(len / min_cell)));
        cell_[a] = len / n_[a];
        origin_[a] = region.lo[a];
      }
    }
  }

  bool overlaps(const Vec3& x, double r, const BallInput& balls, double max_r) const {
    const auto c = cell_of(x);
    long reach[3];
    for (int a = 0; a < 3; ++a) {
      reach[a] = static_cast<long>(std::ceil((r + max_r) / cell_[a]));
      if (n_[a] > 0) reach[a] = std::min(reach[a], (n_[a] - 1) / 2 + 1);
    }
    std::vector<std::int64_t> seen;
    for (long dz = -reach[2]; dz <= reach[2]; ++dz)
      for (long dy = -reach[1]; dy <= reach[1]; ++dy)
        for (long dx = -reach[0]; dx <= reach[0]; ++dx) {
          const std::int64_t k = key(wrap(0, c[0] + dx), wrap(1, c[1] + dy), wrap(2, c[2] + dz));
          if (std::find(seen.begin(), seen.end(), k) != seen.end()) continue;
          seen.push_back(k);
          auto it = cells_.find(k);
          if (it == cells_.end()) continue;
          for (int j : it->second) {
            double d2 = 0;
            for (int a = 0; a < 3; ++a) {
              double d = balls.x[j][a] - x[a];
              if (!region_.cylinder) {
                const double len = region_.hi[a] - region_.lo[a];
                d -= len * std::floor(d / len + 0.5);
              }
              d2 += d * d;
            }
            const double cut = r + balls.r[j];
            if (d2 < cut * cut) return true;
          }
        }
    return false;
  }
  void insert(const Vec3& x, int index) {
    const auto c = cell_of(x);
    cells_[key(c[0], c[1], c[2])].push_back(index);
  }

 private:
  std::array<long, 3> cell_of(const Vec3& x) const {
    std::array<long, 3> c;
    for (int a = 0; a < 3; ++a)
      c[a] = wrap(a, static_cast<long>(std::floor((x[a] - origin_[a]) / cell_[a])));
    return c;
  }
  long wrap(int axis, long c) const {
    if (n_[axis] == 0) return c;
    long s = c % n_[axis];
    return s < 0 ? s + n_[axis] : s;
  }
  static std::int64_t key(long x, long y, long z) {
    return ((x + 1048576) << 42) ^ ((y + 1048576) << 21) ^ (z + 1048576);
  }
  PackRegion region_;
  double cell_[3];
  double origin_[3] = {0, 0, 0};
  long n_[3];
  std::unordered_map<std::int64_t, std::vector<int>> cells_;
};

}  // namespace

BallInput random_pack(const PackRequest& req) {
  if (req.count <= 0) throw std::invalid_argument("pack: ball count must be > 0");
  Rng rng(req.seed);
  BallInput balls;
  const double max_r = req.radius * (1.0 + req.radius_spread) * req.fraction;
  PlacementGrid grid(2.0 * max_r, req.region);
  constexpr int kAttempts = 20000;
  for (std::int64_t i = 0; i < req.count; ++i) {
    const double r = req.radius * req.fraction * (1.0 + req.radius_spread * rng.uniform(-1.0, 1.0));
    bool placed = false;
    for (int attempt = 0; attempt < kAttempts && !placed; ++attempt) {
      Vec3 x;
      if (req.region.cylinder) {
        const double reach = req.region.radius - r;
        if (reach <= 0 || req.region.height <= 2 * r)
          throw std::invalid_argument("pack: the cylinder region is smaller than one ball");
        double px, py;
        do {
          px = rng.uniform(-reach, reach);
          py = rng.uniform(-reach, reach);
        } while (px * px + py * py > reach * reach);
        x = {px, py, rng.uniform(r, req.region.height - r)};
      } else {
        for (int a = 0; a < 3; ++a) x[a] = rng.uniform(req.region.lo[a], req.region.hi[a]);
      }
      if (grid.overlaps(x, r, balls, max_r)) continue;
      grid.insert(x, static_cast<int>(balls.x.size()));
      balls.x.push_back(x);
      balls.r.push_back(r);
      placed = true;
    }
    if (!placed)
      throw std::runtime_error(
          "pack: could not place ball " + std::to_string(i + 1) + " of " +
          std::to_string(req.count) + " without overlap after " + std::to_string(kAttempts) +
          " attempts; lower pack.initial_radius_fraction or raise the porosity");
  }
  sort_spatially(balls, 2.0 * req.radius);
  return balls;
}

}  // namespace dem
