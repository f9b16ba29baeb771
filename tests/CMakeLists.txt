find_package(GTest REQUIRED)
include(GoogleTest)

# One GoogleTest executable per label folder; every test in it carries that CTest label.
function(dem_test_suite label)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${label}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(dem_${label}_tests ${sources})
  target_link_libraries(dem_${label}_tests PRIVATE dem_core GTest::gtest GTest::gmock)
  target_sources(dem_${label}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support/kokkos_main.cpp)
  target_include_directories(dem_${label}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(dem_${label}_tests PRIVATE
    DEM_BINARY="$<TARGET_FILE:dem>" DEM_CONFIGS_DIR="${CMAKE_SOURCE_DIR}/configs"
    DEM_TEST_TMP="${CMAKE_BINARY_DIR}/test-tmp")
  add_dependencies(dem_${label}_tests dem)
  if(TARGET dem-float AND label STREQUAL "e2e")
    add_dependencies(dem_${label}_tests dem-float)  # run.precision = "float" members
  endif()
  # One OpenMP thread per test: ctest -j2 then fills the two cores exactly. Two threads per
  # test would put four threads on two cores, and every kernel's barrier would wait for a
  # descheduled thread (a 100x slowdown of the small-system tests seen in CI). Tests that
  # need two threads say so: e2e tests pass --threads to dem, in-process ones are added below.
  # gtest_discover_tests passes one variable only (a list is split into property arguments);
  # the passive wait policy for the dem processes the tests start is set in kokkos_main.cpp.
  # A device build's test programs need a device to start (Kokkos::initialize) and the build
  # machine may have none: there they list their tests when ctest runs, not after linking.
  set(discovery_mode POST_BUILD)
  if(DEM_DEVICE_BUILD)
    set(discovery_mode PRE_TEST)
  endif()
  gtest_discover_tests(dem_${label}_tests
    PROPERTIES LABELS ${label} ENVIRONMENT OMP_NUM_THREADS=1
    DISCOVERY_TIMEOUT 60 DISCOVERY_MODE ${discovery_mode})
endfunction()

foreach(label unit analytic stability e2e robustness verification)
  dem_test_suite(${label})
endforeach()

# In-process backend comparisons rerun with two OpenMP threads, so the thread count varies too.
foreach(name Clumps.BitIdenticalAcrossBackends)
  add_test(NAME ${name}.TwoThreads COMMAND dem_analytic_tests --gtest_filter=${name})
  set_tests_properties(${name}.TwoThreads PROPERTIES LABELS analytic
    ENVIRONMENT "OMP_PROC_BIND=false;OMP_WAIT_POLICY=passive;OMP_NUM_THREADS=2")
endforeach()

# Seeded mutation fuzzer of the scene and specimen readers (tests/fuzz/fuzz_readers.cpp,
# issue 34): a 20 s pass in CI under the robustness label; the long pass under the sanitizers
# is scripts/sanitize.sh (nightly).
add_executable(dem_fuzz_readers ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_readers.cpp)
target_link_libraries(dem_fuzz_readers PRIVATE dem_core)
add_test(NAME FuzzReaders.TwentySecondsOfMutatedScenesAndSpecimensFindNothing
  COMMAND dem_fuzz_readers --corpus ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus
    --corpus ${CMAKE_SOURCE_DIR}/configs/smoke --corpus ${CMAKE_SOURCE_DIR}/configs/verification
    --seconds 20 --work ${CMAKE_BINARY_DIR}/test-tmp/fuzz)
set_tests_properties(FuzzReaders.TwentySecondsOfMutatedScenesAndSpecimensFindNothing
  PROPERTIES LABELS robustness)
