// dem_bench_sync: what two threads pay to work on one pack, the floor under the 2-thread step
// of a small specimen (docs/performance.md, "The second core"). Each step of the engine is two
// parallel dispatches (the pair kernel, then the per-ball step with its maximum), and between them
// the cache lines that one core wrote and the other reads change cores: the interface balls' states
// and the pair results of the pairs that cross between the threads' halves.
//
//   BM_LineRoundTrip          one cache line bounced between two threads, one per core;
//                             counter round_trip_ns.
//   BM_LinesHandedOver/K      one thread writes K cache lines, the other then reads them all,
//                             and back (the pattern of a kernel's outputs read by the next
//                             kernel on the other core); counters ns_per_handover, ns_per_line.
//   BM_EmptyDispatch          an empty Kokkos::parallel_for over the host execution space's
//                             threads, fenced: the fork and join of one kernel.
//   BM_EmptyMaxReduce         the same as a max-reduction (the per-ball step's dispatch).
//
// Options besides Google Benchmark's: --threads=T (Kokkos' OpenMP threads, 0: its default),
// --cores=A,B (the two CPUs of the first two cases, default 0,1).
#include <benchmark/benchmark.h>
#include <pthread.h>
#include <sched.h>

#include <Kokkos_Core.hpp>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "engine/kokkos_runtime.hpp"

namespace {

int g_cores[2] = {0, 1};

bool pin_to(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

struct alignas(64) Line {  // one cache line each
  std::atomic<long> value{0};
};
static_assert(sizeof(Line) == 64);

// Runs `partner` on the second core while `body` runs on the first; sets the benchmark's error
// when either core cannot be used.
template <class Partner, class Body>
void on_two_cores(benchmark::State& state, Partner partner, Body body) {
  std::atomic<bool> pinned{true};
  std::thread t([&] {
    if (!pin_to(g_cores[1])) pinned = false;
    partner();
  });
  cpu_set_t before;  // restored afterwards: the Kokkos cases run on the threads as Kokkos set them
  const bool saved = pthread_getaffinity_np(pthread_self(), sizeof before, &before) == 0;
  if (!pin_to(g_cores[0])) pinned = false;
  body();
  t.join();
  if (saved) pthread_setaffinity_np(pthread_self(), sizeof before, &before);
  if (!pinned) state.SkipWithError("cannot pin to the cores given by --cores");
}

// Passes a turn back and forth between the two cores through one cache line: the side whose
// turn it is runs work(stamp), then hands the turn over. Returns the seconds per turn.
template <class Work>
double seconds_per_turn(benchmark::State& state, long turns_per_iteration, const Work& work) {
  Line turn;  // odd: the partner's turn; even: the main thread's
  std::atomic<bool> stop{false};
  long turns = 0;
  double seconds = 0;
  on_two_cores(
      state,
      [&] {
        long expect = 1;
        while (!stop.load(std::memory_order_relaxed)) {
          if (turn.value.load(std::memory_order_acquire) == expect) {
            work(expect);
            turn.value.store(expect + 1, std::memory_order_release);
            expect += 2;
          }
        }
      },
      [&] {
        long v = 0;
        for (auto _ : state) {
          const auto t0 = std::chrono::steady_clock::now();
          for (long k = 0; k < turns_per_iteration; ++k) {
            work(v);
            turn.value.store(v + 1, std::memory_order_release);
            while (turn.value.load(std::memory_order_acquire) != v + 2) {
            }
            v += 2;
          }
          seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          turns += 2 * turns_per_iteration;
        }
        stop = true;
      });
  return turns > 0 ? seconds / static_cast<double>(turns) : 0;
}

void BM_LineRoundTrip(benchmark::State& state) {
  state.counters["round_trip_ns"] = 2e9 * seconds_per_turn(state, 10000, [](long) {});
}
BENCHMARK(BM_LineRoundTrip)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_LinesHandedOver(benchmark::State& state) {
  const long lines = state.range(0);
  std::vector<Line> data(static_cast<std::size_t>(lines));
  // Reads every line (the other core wrote them), then writes them for it.
  auto read_then_write = [&](long stamp) {
    long sum = 0;
    for (long k = 0; k < lines; ++k) sum += data[k].value.load(std::memory_order_relaxed);
    for (long k = 0; k < lines; ++k)
      data[k].value.store(stamp + sum % 2, std::memory_order_relaxed);
  };
  const double per = 1e9 * seconds_per_turn(state, 200, read_then_write);
  state.counters["ns_per_handover"] = per;
  state.counters["ns_per_line"] = per / static_cast<double>(lines);
}
BENCHMARK(BM_LinesHandedOver)
    ->Arg(1)
    ->Arg(64)
    ->Arg(256)
    ->Arg(1024)
    ->Arg(4096)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Host lambdas: the host execution space needs no device annotation in any build.
using Host = Kokkos::DefaultHostExecutionSpace;

void BM_EmptyDispatch(benchmark::State& state) {
  const int n = Host().concurrency();
  for (auto _ : state) {
    Kokkos::parallel_for("empty", Kokkos::RangePolicy<Host>(0, n), [](const int) {});
    Host().fence();
  }
  state.counters["threads"] = n;
}
BENCHMARK(BM_EmptyDispatch)->Unit(benchmark::kMicrosecond)->UseRealTime();

void BM_EmptyMaxReduce(benchmark::State& state) {
  const int n = Host().concurrency();
  for (auto _ : state) {
    double m = 0;
    Kokkos::parallel_reduce(
        "empty_max", Kokkos::RangePolicy<Host>(0, n),
        [](const int k, double& v) {
          if (k > v) v = k;
        },
        Kokkos::Max<double>(m));
    benchmark::DoNotOptimize(m);
  }
  state.counters["threads"] = n;
}
BENCHMARK(BM_EmptyMaxReduce)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  int threads = 0;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--threads=", 10) == 0) {
      threads = std::atoi(argv[i] + 10);
    } else if (std::strncmp(argv[i], "--cores=", 8) == 0) {
      if (std::sscanf(argv[i] + 8, "%d,%d", &g_cores[0], &g_cores[1]) != 2 || g_cores[0] < 0 ||
          g_cores[1] < 0 || g_cores[0] == g_cores[1]) {
        std::fprintf(stderr, "--cores: expected two different CPU numbers A,B, got '%s'\n",
                     argv[i] + 8);
        return 2;
      }
    } else {
      args.push_back(argv[i]);
    }
  }
  int count = static_cast<int>(args.size());
  benchmark::Initialize(&count, args.data());
  if (benchmark::ReportUnrecognizedArguments(count, args.data())) return 1;
  dem::KokkosRuntime runtime(threads);
  benchmark::AddCustomContext("cores",
                              std::to_string(g_cores[0]) + "," + std::to_string(g_cores[1]));
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
