// Ball files (docs/ball-files.md): the balls of a scene read from a CSV file with a header
// line or from an HDF5 file with the specimen layout (output/specimen_file.hpp), chosen by
// the file name (.csv; .h5 / .hdf5). Every error is a SceneError that names the ball file,
// the line (CSV) or dataset and row (HDF5), the column and the expected value. Host-only.
#pragma once

#include <string>
#include <vector>

#include "scene/scene.hpp"

namespace dem {

std::vector<BallSettings> read_ball_file(const std::string& path);
std::vector<BallSettings> read_ball_csv(const std::string& path);
std::vector<BallSettings> read_ball_h5(const std::string& path);

// The checks every placed ball passes, from a file or a [[ball]] table (`where` names it,
// e.g. "line 4" or "ball[2]"): finite values, radius > 0, a fixed ball at rest.
void check_ball(const std::string& file, const std::string& where, const BallSettings& b);

}  // namespace dem
