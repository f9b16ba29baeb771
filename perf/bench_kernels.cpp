// dem_bench_kernels: Google Benchmark cases on prepared periodic packs of the peer scene
// (configs/bench/periodic_1k.toml, the settled 1000-ball box replicated to 1e4 and 1e5).
//
//   BM_Cycle/N/K     K calculation cycles (Engine::cycle(K)) per iteration on N balls, main
//                    stage running (compression, friction, dashpots); items_per_second =
//                    particle-steps per second.
//   BM_Rebuild/N     Engine::force_rebuild() then cycle(1): a neighbour rebuild plus one step;
//                    items_per_second = balls per second.
//
// Options besides Google Benchmark's: --threads=T (OpenMP threads, 0: Kokkos' default),
// --scene=FILE (default: the peer scene of the source tree).
#include <benchmark/benchmark.h>

#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "bench_pack.hpp"
#include "engine/kokkos_runtime.hpp"
#include "scene/load_scene.hpp"

namespace {

std::string g_scene = DEM_BENCH_SCENE;
std::map<int, dem::bench::PreparedPack> g_packs;

std::array<int, 3> tile_for(int n) {
  switch (n) {
    case 1000:
      return {1, 1, 1};
    case 10000:
      return {5, 2, 1};
    case 100000:
      return {5, 5, 4};
    case 1000000:
      return {10, 10, 10};
    default:
      throw std::invalid_argument("no tiling of the 1000-ball box gives " + std::to_string(n));
  }
}

// Prepared once per size: the settled 1000-ball pack replicated, main stage set up and
// warmed up for 200 steps so that contacts carry shear history.
dem::Engine& engine_for(int n, const dem::Scene& scene) {
  auto it = g_packs.find(n);
  if (it == g_packs.end()) {
    const auto t = tile_for(n);
    dem::bench::PreparedPack pack = dem::bench::prepare_replicated(scene, t[0], t[1], t[2]);
    dem::bench::start_main_stage(*pack.engine, scene);
    pack.engine->cycle(200);
    it = g_packs.emplace(n, std::move(pack)).first;
  }
  return *it->second.engine;
}

const dem::Scene& scene() {
  static const dem::Scene s = dem::load_scene_file(g_scene);
  return s;
}

void BM_Cycle(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const std::int64_t k = state.range(1);
  dem::Engine& e = engine_for(n, scene());
  const std::int64_t builds0 = e.neighbour_builds();
  for (auto _ : state) e.cycle(k);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(e.ball_count()) * k);
  state.counters["pairs_per_ball"] = static_cast<double>(e.pair_count()) / e.ball_count();
  state.counters["builds_per_1000_steps"] =
      1000.0 * static_cast<double>(e.neighbour_builds() - builds0) / (state.iterations() * k);
}
BENCHMARK(BM_Cycle)
    ->Args({1000, 100})
    ->Args({10000, 10})
    ->Args({100000, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_Rebuild(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  dem::Engine& e = engine_for(n, scene());
  for (auto _ : state) {
    e.force_rebuild();
    e.cycle(1);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(e.ball_count()));
}
BENCHMARK(BM_Rebuild)
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  int threads = 0;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--threads=", 10) == 0)
      threads = std::atoi(argv[i] + 10);
    else if (std::strncmp(argv[i], "--scene=", 8) == 0)
      g_scene = argv[i] + 8;
    else
      args.push_back(argv[i]);
  }
  int count = static_cast<int>(args.size());
  benchmark::Initialize(&count, args.data());
  if (benchmark::ReportUnrecognizedArguments(count, args.data())) return 1;
  dem::KokkosRuntime runtime(threads);
  benchmark::AddCustomContext("threads", std::to_string(threads));
  benchmark::AddCustomContext("scene", g_scene);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  g_packs.clear();  // engines hold Kokkos views: release them before Kokkos::finalize
  return 0;
}
