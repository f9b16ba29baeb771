# Benchmarks: added below.

# dem_bench: prepares a scene's pack exactly like `dem run`, optionally exports it as a
# LAMMPS data file, then times Engine::cycle (perf/README.md).
add_executable(dem_bench dem_bench.cpp bench_pack.cpp)
target_link_libraries(dem_bench PRIVATE dem_core CLI11::CLI11)
target_include_directories(dem_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# dem_bench_float: the same on the float engine, for the precision trade at every size
# (docs/performance.md); not built by default: `cmake --build build/openmp --target
# dem_bench_float`.
if(TARGET dem_core_float)
  add_executable(dem_bench_float EXCLUDE_FROM_ALL dem_bench.cpp bench_pack.cpp)
  target_link_libraries(dem_bench_float PRIVATE dem_core_float CLI11::CLI11)
  target_include_directories(dem_bench_float PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()

# dem_bench_kernels: Google Benchmark cases on prepared periodic packs.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(dem_bench_kernels bench_kernels.cpp bench_pack.cpp)
  target_link_libraries(dem_bench_kernels PRIVATE dem_core benchmark::benchmark)
  target_include_directories(dem_bench_kernels PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(dem_bench_kernels PRIVATE
                             DEM_BENCH_SCENE="${CMAKE_SOURCE_DIR}/configs/bench/periodic_1k.toml")
  # dem_bench_streams: memory bandwidth against the number of arrays read at once.
  add_executable(dem_bench_streams bench_streams.cpp)
  target_link_libraries(dem_bench_streams PRIVATE dem_flags benchmark::benchmark)
  # dem_bench_sync: the cost of two threads sharing a pack (cache lines changing cores, the
  # fork and join of a kernel).
  add_executable(dem_bench_sync bench_sync.cpp)
  target_link_libraries(dem_bench_sync PRIVATE dem_core benchmark::benchmark)
else()
  message(STATUS "Google Benchmark not found: dem_bench_kernels, dem_bench_streams and "
                 "dem_bench_sync are not built")
endif()
