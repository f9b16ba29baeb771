// run.precision (docs/scene-reference.md): the floating-point type of state and forces is
// fixed when the engine is compiled (DEM_PRECISION), so a scene that asks for the other one
// runs in the sibling executable built with it, `dem-float` next to `dem` (the target
// `dem-float` of the same build tree, not built by default).
#pragma once

#include <string>
#include <vector>

#include "scene/scene.hpp"

namespace dem {

// "double" or "float": what this executable was built with.
const char* built_precision();

// True when `precision` (a scene's run.precision; empty: the build's own) is not this build's.
bool needs_other_precision(const std::string& precision);

// The executable built with `precision` beside this one. Throws std::runtime_error naming the
// run.precision value, the path looked for and the command that builds it.
std::string precision_binary(const std::string& precision);

// A run of the other precision starts from a specimen the double engine prepared: float
// positions (1e-9 m resolution at 1 cm) cannot resolve the overlaps that SPEC 7's
// equilibrium test needs, so the float engine's preparation settles to its step limit in
// every round (the v6 smoke was still preparing after 12 minutes, against seconds in
// double). Throws std::invalid_argument with the two commands to use instead when `scene`
// needs the other precision, prepares a specimen and has none (`specimen` empty).
void require_specimen_for_other_precision(const Scene& scene, const std::string& specimen);

// Runs `binary` with `args` (argv[1...]), waits; returns its exit status, 128 + signal when a
// signal ended it.
int run_process(const std::string& binary, const std::vector<std::string>& args);

}  // namespace dem
