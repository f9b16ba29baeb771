// Checks of a prepared specimen's contents (read_specimen, SPEC 7): every value a run would
// start from must be one the engine can integrate. Structure (dataset types, shapes and
// lengths) is checked while reading; these checks see the assembled Specimen.
#pragma once

#include <string>

#include "output/specimen_file.hpp"

namespace dem {

// Throws std::invalid_argument "specimen '<path>': dataset <name> row <k>: ..." for: no ball;
// a non-finite position, velocity or spin; a radius that is not finite and > 0, or larger
// than the extent of the specimen (ball centres and walls: a corrupted value such as 1e30 m);
// a wall point, normal, radius or height that is not finite, a normal that is not a unit
// vector, a negative wall radius or height, a walls/active other than 0 or 1, an empty or
// repeated wall name; a bond state other than bonded / broken / removed (1, 2, 3), a bond
// ball id out of range, a bond of a ball with itself.
void validate_specimen(const Specimen& s, const std::string& path);

}  // namespace dem
