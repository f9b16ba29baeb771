// dem_bench: throughput of Engine::cycle on a scene's prepared pack (perf/README.md).
//
//   dem_bench --scene configs/bench/periodic_1k.toml [--set key=value ...] [--threads T]
//             [--warmup W] [--steps S] [--write-lammps-data FILE] [--read-lammps-data FILE]
//             [--pack-only]
//
// 1. the pack: random_pack + grow_and_settle (tiling by pack.tile), as `dem run` does it, or
//    --read-lammps-data FILE (a pack written earlier by --write-lammps-data);
// 2. --write-lammps-data FILE exports it (atom_style sphere) so LAMMPS starts from the
//    identical positions and velocities; --pack-only stops here;
// 3. the main stage's set-up (strain rate, timestep via choose_timestep), W untimed steps,
//    then S timed steps of Engine::cycle; prints one machine-readable line
//      DEM_BENCH N=... threads=... steps=... seconds=... pps=... contacts_per_ball=... ...
//    pps = N x S / seconds (particle-steps per second); ns_per_contact_update = seconds /
//    (S x touching-or-bonded contacts at the end), the whole step's cost per contact;
//    peak_rss_bytes = the process's peak resident memory (preparation included), rss_bytes =
//    its resident memory after the timed steps, ball_bytes / contact_bytes = the bytes of
//    the per-ball arrays / of the contact set (pairs, results, history, break log),
//    precision = the Real of state and forces (dem_bench_float: float; it needs
//    --read-lammps-data, as a float pack cannot be prepared).
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>

#include "bench_pack.hpp"
#include "engine/backend.hpp"
#include "engine/kokkos_runtime.hpp"
#include "scene/load_scene.hpp"
#include "scene/scene_error.hpp"

namespace {

// Peak resident memory of the process so far (bytes): pack preparation included, so an
// upper bound on what the engine holds.
long long peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<long long>(u.ru_maxrss) * 1024;  // Linux reports kB
}

// Resident memory now (bytes): after the timed steps, what the engine holds.
long long rss_bytes() {
  long long pages = 0, resident = 0;
  if (std::FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%lld %lld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return resident * sysconf(_SC_PAGESIZE);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int run(const dem::Scene& scene, int threads, std::int64_t warmup, std::int64_t steps,
        const std::string& write_data, const std::string& read_data, bool pack_only) {
  dem::KokkosRuntime runtime(threads);
  const dem::Backend backend = dem::parse_backend(scene.run.backend);
  const int concurrency = dem::backend_concurrency(backend);
  const auto& tile = scene.pack.tile;
  std::unique_ptr<dem::Engine> engine;
  if (read_data.empty()) {
    dem::bench::PreparedPack pack = dem::bench::prepare_pack(scene);
    engine = std::move(pack.engine);
    fmt::print(
        "DEM_PACK N={} tile={}x{}x{} threads={} seconds={:.3f} grow_steps={} settle_steps={} "
        "solid_fraction={:.4f} coordination={:.3f} unbalanced_ratio={:.3g}\n",
        engine->ball_count(), tile[0], tile[1], tile[2], concurrency, pack.seconds,
        pack.report.grow_steps, pack.report.settle_steps, pack.report.solid_fraction,
        pack.report.coordination, pack.report.unbalanced_ratio);
  } else {
    const auto t0 = std::chrono::steady_clock::now();
    engine = dem::bench::read_lammps_data(scene, read_data);
    fmt::print("DEM_LOAD N={} file={} seconds={:.3f}\n", engine->ball_count(), read_data,
               seconds_since(t0));
  }
  if (!write_data.empty()) {
    dem::bench::write_lammps_data(
        *engine, dem::bench::scene_density(scene), write_data,
        fmt::format("dem_bench pack of {} ({} balls)", scene.source, engine->ball_count()));
    fmt::print("DEM_DATA file={}\n", write_data);
  }
  std::fflush(stdout);
  if (pack_only) return 0;

  const dem::TimestepChoice dt = dem::bench::start_main_stage(*engine, scene);
  const auto tw = std::chrono::steady_clock::now();
  if (warmup > 0) engine->cycle(warmup);
  const double warm_s = seconds_since(tw);
  const std::int64_t builds0 = engine->neighbour_builds();
  const auto t0 = std::chrono::steady_clock::now();
  engine->cycle(steps);
  const double seconds = seconds_since(t0);
  const std::int64_t builds = engine->neighbour_builds() - builds0;
  const dem::Measurements m = engine->measure();  // outside the timed loop, as in LAMMPS
  const int n = engine->ball_count();
  const double pps = seconds > 0 ? static_cast<double>(n) * steps / seconds : 0.0;
  fmt::print(
      "DEM_BENCH N={} threads={} steps={} seconds={:.6f} pps={:.0f} contacts_per_ball={:.3f} "
      "pairs_per_ball={:.3f} builds={} warmup={} warmup_seconds={:.3f} dt={:.6g} "
      "t_crit={:.6g} backend={} model={} bonds={} ns_per_contact_update={:.3f} "
      "peak_rss_bytes={} rss_bytes={} ball_bytes={} contact_bytes={} precision={}\n",
      n, concurrency, steps, seconds, pps, m.coordination,
      static_cast<double>(engine->pair_count()) / n, builds, warmup, warm_s, dt.dt, dt.t_crit,
      dem::backend_name(backend), scene.contact.model, m.bonds,
      m.contacts > 0 ? seconds * 1e9 / (static_cast<double>(steps) * m.contacts) : 0.0,
      peak_rss_bytes(), rss_bytes(), engine->particles().bytes(), engine->contact_bytes(),
      sizeof(dem::Real) == sizeof(float) ? "float" : "double");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dem_bench: Engine::cycle throughput on a prepared pack"};
  std::string scene_path, write_data, read_data;
  std::vector<std::string> overrides;
  int threads = 0;
  std::int64_t warmup = 0, steps = -1;
  bool pack_only = false;
  app.add_option("--scene", scene_path, "scene file (TOML)")->required()->check(CLI::ExistingFile);
  app.add_option("--set", overrides, "override a scene key: key.path=value (repeatable)");
  app.add_option("--threads", threads, "threads of the OpenMP backend (0: Kokkos' default)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--warmup", warmup, "untimed steps before the timed run")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--steps", steps, "timed steps (default: run.steps of the scene)");
  app.add_option("--write-lammps-data", write_data,
                 "write the prepared pack as a LAMMPS data file (atom_style sphere)");
  app.add_option("--read-lammps-data", read_data,
                 "start from a pack written by --write-lammps-data instead of preparing one")
      ->check(CLI::ExistingFile);
  app.add_flag("--pack-only", pack_only, "stop after preparing (and writing) the pack");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  // A float pack cannot be prepared (docs/tradeoffs.md, Floating-point precision).
  if (sizeof(dem::Real) == sizeof(float) && read_data.empty()) {
    std::fprintf(stderr,
                 "dem_bench: this build has float state and forces: --read-lammps-data FILE is "
                 "required (a pack written by the double dem_bench with --write-lammps-data)\n");
    return 2;
  }
  try {
    const dem::Scene scene = dem::load_scene_file(scene_path, overrides);
    if (steps < 0) steps = scene.run.steps;
    return run(scene, threads, warmup, steps, write_data, read_data, pack_only);
  } catch (const dem::SceneError& e) {
    std::fprintf(stderr, "dem_bench: scene error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dem_bench: error: %s\n", e.what());
    return 1;
  }
}
