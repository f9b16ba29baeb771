// A prepared specimen (SPEC 7) on disk, DIR/specimen.h5, so that a sweep prepares once:
//   balls/position (n,3) m, balls/radius (n) m, balls/velocity (n,3) m/s, balls/spin (n,3)
//   rad/s; walls/point (w,3) m, walls/normal (w,3), walls/radius (w) m, walls/height (w) m,
//   walls/active (w); bonds/ball_i, bonds/ball_j, bonds/state (BondState: bonded, or the
//   remembered broken / removed pairs); attributes wall_names (one per line), scene (the
//   preparing scene, TOML), preparation (the report, JSON), engine_version.
// Ball order is the engine's, so global ids are row indices. Contact history other than
// bonds is not stored: the test's contact law starts every contact fresh anyway.
#pragma once

#include <string>
#include <vector>

#include "engine/engine.hpp"

namespace dem {

struct SpecimenWall {
  std::string name;
  Vec3 point{0, 0, 0}, normal{0, 0, 1};
  double radius = 0, height = 0;
  bool active = true;
};

struct Specimen {
  BallInput balls;
  std::vector<SpecimenWall> walls;
  std::vector<BondRecord> bonds;
  std::string scene, preparation, engine_version;
};

void write_specimen(const std::string& path, const Engine& engine, const std::string& scene,
                    const std::string& preparation, const std::string& engine_version);
Specimen read_specimen(const std::string& path);

}  // namespace dem
