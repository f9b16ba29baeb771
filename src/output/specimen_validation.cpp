#include "output/specimen_validation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "kernels/contact/bond.hpp"

namespace dem {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& dataset, std::size_t row,
                       const std::string& what) {
  throw std::invalid_argument(
      fmt::format("specimen '{}': dataset {} row {}: {}", path, dataset, row, what));
}

bool finite(const Vec3& a) {
  return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]);
}

std::string text(const Vec3& a) {
  return fmt::format("({:.6g}, {:.6g}, {:.6g})", a[0], a[1], a[2]);
}

void check_finite(const std::vector<Vec3>& v, const std::string& path, const std::string& name) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!finite(v[i])) fail(path, name, i, "not finite: " + text(v[i]));
}

// Diagonal of the box holding every ball centre, wall point and cylinder radius: no ball of
// a specimen can be larger than the specimen itself.
double extent(const Specimen& s) {
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  auto add = [&](const Vec3& p, double r) {
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], p[d] - r);
      hi[d] = std::max(hi[d], p[d] + r);
    }
  };
  for (const Vec3& x : s.balls.x) add(x, 0.0);
  for (const SpecimenWall& w : s.walls) add(w.point, w.radius);
  double sum = 0;
  for (int d = 0; d < 3; ++d) sum += (hi[d] - lo[d]) * (hi[d] - lo[d]);
  return std::sqrt(sum);
}

}  // namespace

void validate_specimen(const Specimen& s, const std::string& path) {
  const std::size_t n = s.balls.x.size();
  if (n == 0)
    throw std::invalid_argument("specimen '" + path +
                                "': dataset balls/position holds no ball (a specimen needs at "
                                "least one)");
  check_finite(s.balls.x, path, "balls/position");
  check_finite(s.balls.v, path, "balls/velocity");
  check_finite(s.balls.w, path, "balls/spin");
  for (std::size_t w = 0; w < s.walls.size(); ++w) {
    const SpecimenWall& wall = s.walls[w];
    if (wall.name.empty()) fail(path, "wall_names (attribute)", w, "empty wall name");
    for (std::size_t u = 0; u < w; ++u)
      if (s.walls[u].name == wall.name)
        fail(path, "wall_names (attribute)", w, "wall name '" + wall.name + "' repeated");
    if (!finite(wall.point)) fail(path, "walls/point", w, "not finite: " + text(wall.point));
    if (!finite(wall.normal)) fail(path, "walls/normal", w, "not finite: " + text(wall.normal));
    const double len = std::sqrt(wall.normal[0] * wall.normal[0] + wall.normal[1] * wall.normal[1] +
                                 wall.normal[2] * wall.normal[2]);
    if (std::abs(len - 1.0) > 1e-9)
      fail(path, "walls/normal", w, "expected a unit vector, got " + text(wall.normal));
    if (!(std::isfinite(wall.radius) && wall.radius >= 0))
      fail(path, "walls/radius", w,
           fmt::format("expected a finite value >= 0 m, got {}", wall.radius));
    if (!(std::isfinite(wall.height) && wall.height >= 0))
      fail(path, "walls/height", w,
           fmt::format("expected a finite value >= 0 m, got {}", wall.height));
  }
  const double size = extent(s);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = s.balls.r[i];
    if (!(std::isfinite(r) && r > 0))
      fail(path, "balls/radius", i, fmt::format("expected a finite radius > 0 m, got {}", r));
    if (size > 0 && r > size)
      fail(path, "balls/radius", i,
           fmt::format("radius {} m is larger than the specimen ({} m across its ball centres and "
                       "walls): a corrupted value",
                       r, size));
  }
  for (std::size_t k = 0; k < s.bonds.size(); ++k) {
    const BondRecord& b = s.bonds[k];
    if (b.state != kBonded && b.state != kBroken && b.state != kRemoved)
      fail(path, "bonds/state", k,
           fmt::format("expected {} (bonded), {} (broken) or {} (removed), got {}",
                       static_cast<int>(kBonded), static_cast<int>(kBroken),
                       static_cast<int>(kRemoved), b.state));
    for (const auto& [name, id] :
         {std::pair{"bonds/ball_i", b.gi}, std::pair{"bonds/ball_j", b.gj}})
      if (id < 0 || static_cast<std::size_t>(id) >= n)
        fail(path, name, k, fmt::format("ball id {} out of range 0..{}", id, n - 1));
    if (b.gi == b.gj) fail(path, "bonds/ball_j", k, fmt::format("bonds ball {} to itself", b.gi));
  }
}

}  // namespace dem
