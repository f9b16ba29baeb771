#include "scene/ball_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>

#include "scene/scene_error.hpp"

namespace dem {

namespace {

bool ends_with(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void check_finite(const std::string& file, const std::string& where, const char* key,
                  const Vec3d& v) {
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(v[a]))
      throw SceneError(file, fmt::format("{}, {}", where, key), "finite numbers",
                       fmt::format("[{}, {}, {}]", v[0], v[1], v[2]));
}

}  // namespace

void check_ball(const std::string& file, const std::string& where, const BallSettings& b) {
  check_finite(file, where, "position", b.position);
  if (!(std::isfinite(b.radius) && b.radius > 0))
    throw SceneError(file, where + ", radius", "a number > 0 (m)", fmt::format("{}", b.radius));
  check_finite(file, where, "velocity", b.velocity);
  check_finite(file, where, "spin", b.spin);
  // A fixed ball never moves: a velocity would be dropped silently, so it is refused.
  const Vec3d zero{0.0, 0.0, 0.0};
  if (b.fixed && (b.velocity != zero || b.spin != zero))
    throw SceneError(file, where + ", fixed",
                     "velocity and spin 0 for a fixed ball (it never moves)",
                     fmt::format("velocity [{}, {}, {}], spin [{}, {}, {}]", b.velocity[0],
                                 b.velocity[1], b.velocity[2], b.spin[0], b.spin[1], b.spin[2]));
}

std::vector<BallSettings> read_ball_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw SceneError(path, "", "a ball file (pack.file)",
                     std::filesystem::exists(path, ec) ? "not a regular file" : "no such file");
  std::vector<BallSettings> balls;
  if (ends_with(path, ".csv"))
    balls = read_ball_csv(path);
  else if (ends_with(path, ".h5") || ends_with(path, ".hdf5"))
    balls = read_ball_h5(path);
  else
    throw SceneError(path, "", "a ball file named *.csv, *.h5 or *.hdf5", "another name");
  if (balls.empty()) throw SceneError(path, "", "at least one ball", "none");
  return balls;
}

}  // namespace dem
