// dem_bench_streams: how the machine's memory bandwidth depends on the number of arrays read
// at once, the question behind the weak-scaling gap (docs/performance.md, "What is left").
// A step reads each per-ball and per-pair array of the engine as its own sequential stream
// (SoA storage): about 16 in the linear pair kernel and in the integration, about 25 in the
// bonded Burgers pair kernel. Once the arrays exceed the caches, each stream has to be
// recognised and fetched ahead by the hardware prefetchers, which track a limited number.
//
//   BM_ConcurrentStreams/K   one thread reads K arrays of 512 MiB / K doubles each, element
//                            by element in lockstep (a cache line of each per round);
//                            bytes_per_second = the bandwidth it gets.
#include <benchmark/benchmark.h>

#include <cstddef>
#include <cstdlib>
#include <memory>
#include <vector>

namespace {

constexpr long kTotalBytes = 512l << 20;  // far beyond the caches

struct FreeDeleter {
  void operator()(double* p) const { std::free(p); }
};

void BM_ConcurrentStreams(benchmark::State& state) {
  const int streams = static_cast<int>(state.range(0));
  const long n = kTotalBytes / 8 / streams / 8 * 8;
  std::vector<std::unique_ptr<double, FreeDeleter>> arrays;
  std::vector<const double*> rows;
  for (int k = 0; k < streams; ++k) {
    // Page-aligned plus a per-array offset of whole cache lines, so that element i of the K
    // arrays does not fall in one cache set.
    const long pad = 8 * (k % 64);
    // aligned_alloc needs a size that is a multiple of the alignment.
    const std::size_t bytes = ((n + 512) * sizeof(double) + 4095) / 4096 * 4096;
    auto* p = static_cast<double*>(std::aligned_alloc(4096, bytes));
    if (!p) {
      state.SkipWithError("allocation failed");
      return;
    }
    for (long i = 0; i < n + 512; ++i) p[i] = 1.0;
    arrays.emplace_back(p);
    rows.push_back(p + pad);
  }
  for (auto _ : state) {
    double sum[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    for (long i = 0; i < n; i += 8)
      for (int k = 0; k < streams; ++k) {
        const double* line = rows[k] + i;
        for (int l = 0; l < 8; ++l) sum[l] += line[l];
      }
    benchmark::DoNotOptimize(sum);
  }
  state.SetBytesProcessed(state.iterations() * n * streams * static_cast<long>(sizeof(double)));
}
BENCHMARK(BM_ConcurrentStreams)
    ->Arg(4)
    ->Arg(8)
    ->Arg(12)
    ->Arg(16)
    ->Arg(20)
    ->Arg(24)
    ->Arg(28)
    ->Arg(32)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
