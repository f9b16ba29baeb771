#include "run/memory_budget.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <climits>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "protocol/scene_setup.hpp"

namespace dem {

namespace {

constexpr double kLinearBytesPerBall = 592;   // docs/performance.md, linear law
constexpr double kBurgersBytesPerBall = 894;  // docs/performance.md, bonded Burgers law

}  // namespace

MemoryEstimate estimate_memory(const Scene& scene, std::int64_t specimen_balls) {
  MemoryEstimate m;
  if (specimen_balls > 0) {
    m.balls = specimen_balls;
  } else if (!scene.balls.empty()) {  // placed balls ([[ball]] tables or pack.file)
    m.balls = static_cast<std::int64_t>(scene.balls.size());
  } else {
    const double tiles =
        static_cast<double>(scene.pack.tile[0]) * scene.pack.tile[1] * scene.pack.tile[2];
    const double n = static_cast<double>(pack_request(scene).count) * tiles;
    m.balls = n >= static_cast<double>(INT64_MAX) ? INT64_MAX : static_cast<std::int64_t>(n);
  }
  m.bytes_per_ball = scene.contact.model == "linear" ? kLinearBytesPerBall : kBurgersBytesPerBall;
  m.bytes = static_cast<double>(m.balls) * m.bytes_per_ball;
  return m;
}

double available_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("MemAvailable:", 0) != 0) continue;
    std::istringstream fields(line.substr(13));
    double kib = 0;
    if (fields >> kib) return kib * 1024.0;
  }
  const long pages = ::sysconf(_SC_AVPHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * page : 0.0;
}

void check_memory_budget(const Scene& scene, std::int64_t specimen_balls, bool allow_large) {
  const MemoryEstimate m = estimate_memory(scene, specimen_balls);
  const std::string source =
      specimen_balls > 0 ? "the specimen"
                         : "pack.count, or pack.porosity and material.radius by Eq. 4.1, times "
                           "pack.tile";
  if (m.balls > INT_MAX)
    throw std::invalid_argument(
        fmt::format("{}: {:.4g} balls ({}) exceed the engine's limit of {} (32-bit ball ids)",
                    scene.source, static_cast<double>(m.balls), source, INT_MAX));
  const double available = available_memory_bytes();
  if (allow_large || available <= 0 || m.bytes <= available) return;
  throw std::invalid_argument(fmt::format(
      "{}: {} balls ({}) need about {:.3g} GB ({} bytes per ball, contact.model \"{}\"), more "
      "than the {:.3g} GB of memory available (MemAvailable); check the keys, or pass "
      "--allow-large to run anyway",
      scene.source, m.balls, source, m.bytes / 1e9, m.bytes_per_ball, scene.contact.model,
      available / 1e9));
}

}  // namespace dem
