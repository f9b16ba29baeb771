// HDF5 ball files (docs/ball-files.md): the ball datasets of the specimen layout
// (output/specimen_file.hpp): balls/position (n,3) and balls/radius (n) required,
// balls/velocity (n,3), balls/spin (n,3) (float) and balls/fixed (n, integer 0/1) optional.
// A specimen.h5 written by `dem prepare` is a valid ball file (its walls and bonds are not
// read: the scene's walls apply).
#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <stdexcept>

#include "output/history_writer.hpp"
#include "scene/ball_file.hpp"
#include "scene/scene_error.hpp"

namespace dem {

namespace {

struct Datasets {
  const std::string& path;
  std::vector<std::string> names;
  std::size_t n = 0;  // balls (rows of balls/radius)

  bool has(const std::string& name) const {
    return std::find(names.begin(), names.end(), name) != names.end();
  }
  // A float dataset of n rows of `width` values; empty when optional and absent.
  std::vector<double> floats(const std::string& name, std::size_t width, bool required) const {
    if (!has(name)) {
      if (required)
        throw SceneError(path, name,
                         fmt::format("a float dataset of shape ({}{})",
                                     n > 0 ? fmt::format("{}", n) : "n", width == 3 ? ", 3" : ""),
                         "no such dataset");
      return {};
    }
    std::vector<double> v;
    try {
      v = HistoryWriter::read_column(path, name);
    } catch (const std::runtime_error& e) {
      throw SceneError(path, name, "a float (double) dataset", e.what());
    }
    if (n > 0 && v.size() != n * width)
      throw SceneError(path, name, fmt::format("{} values ({} balls x {})", n * width, n, width),
                       fmt::format("{}", v.size()));
    return v;
  }
};

}  // namespace

std::vector<BallSettings> read_ball_h5(const std::string& path) {
  Datasets d{path, {}, 0};
  try {
    d.names = HistoryWriter::list_datasets(path);
  } catch (const std::runtime_error& e) {
    throw SceneError(path, "", "an HDF5 ball file", e.what());
  }
  const std::vector<double> radius = d.floats("balls/radius", 1, true);
  d.n = radius.size();
  if (d.n == 0) throw SceneError(path, "balls/radius", "at least one ball", "an empty dataset");
  const std::vector<double> x = d.floats("balls/position", 3, true);
  const std::vector<double> v = d.floats("balls/velocity", 3, false);
  const std::vector<double> w = d.floats("balls/spin", 3, false);
  std::vector<std::int64_t> fixed;
  if (d.has("balls/fixed")) {
    try {
      fixed = HistoryWriter::read_int_column(path, "balls/fixed");
    } catch (const std::runtime_error& e) {
      throw SceneError(path, "balls/fixed", "an integer dataset of 0 and 1", e.what());
    }
    if (fixed.size() != d.n)
      throw SceneError(path, "balls/fixed", fmt::format("{} values (one per ball)", d.n),
                       fmt::format("{}", fixed.size()));
  }
  std::vector<BallSettings> balls(d.n);
  for (std::size_t i = 0; i < d.n; ++i) {
    BallSettings& b = balls[i];
    b.position = {x[3 * i], x[3 * i + 1], x[3 * i + 2]};
    b.radius = radius[i];
    if (!v.empty()) b.velocity = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
    if (!w.empty()) b.spin = {w[3 * i], w[3 * i + 1], w[3 * i + 2]};
    if (!fixed.empty()) {
      if (fixed[i] != 0 && fixed[i] != 1)
        throw SceneError(path, fmt::format("balls/fixed row {}", i), "0 or 1",
                         fmt::format("{}", fixed[i]));
      b.fixed = fixed[i] == 1;
    }
    check_ball(path, fmt::format("balls row {}", i), b);
  }
  return balls;
}

}  // namespace dem
