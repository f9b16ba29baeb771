// What the command line needs of the layers below run/ (the driver includes run/ only):
// the engine's parallel runtime for the process's lifetime, its thread bound, and the
// `dem info` text.
#pragma once

#include <string>

#include "engine/kokkos_runtime.hpp"

namespace dem {

// Kokkos initialised with `threads` (0: its default) until destruction; above
// kMaxHostThreads it throws std::invalid_argument.
using ProcessRuntime = KokkosRuntime;

// `dem info`: engine and Kokkos versions, enabled backends with their threads, precision.
std::string engine_info();

}  // namespace dem
