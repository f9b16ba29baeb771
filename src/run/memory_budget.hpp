// The memory a scene asks for, estimated before any work (issue 34, defect 9): a mistyped
// material.radius = 1e-6 asks for 1.2e11 balls (Eq. 4.1) and would grow without bound.
// Bytes per ball are the engine's counted figures of docs/performance.md ("Memory per
// ball"): 592 for the linear law, 894 for the bonded Burgers law (taken for every other law).
#pragma once

#include <cstdint>
#include <string>

#include "scene/scene.hpp"

namespace dem {

struct MemoryEstimate {
  std::int64_t balls = 0;
  double bytes_per_ball = 0;
  double bytes = 0;
};

// balls: `specimen_balls` when > 0 (a --specimen run), else the scene's pack (pack.count or
// Eq. 4.1, times the pack.tile replicas).
MemoryEstimate estimate_memory(const Scene& scene, std::int64_t specimen_balls);

// MemAvailable of /proc/meminfo, else sysconf's available pages; 0 when neither is known.
double available_memory_bytes();

// Throws std::invalid_argument (exit status 2) when the ball count exceeds the engine's
// 32-bit ball ids, or, unless allow_large (`--allow-large`), when the estimate exceeds the
// available memory; the message names the count, the estimate and the keys that set them.
void check_memory_budget(const Scene& scene, std::int64_t specimen_balls, bool allow_large);

}  // namespace dem
