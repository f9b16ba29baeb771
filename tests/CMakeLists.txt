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
  gtest_discover_tests(dem_${label}_tests
    PROPERTIES LABELS ${label} ENVIRONMENT "OMP_PROC_BIND=false;OMP_NUM_THREADS=2;OMP_WAIT_POLICY=passive"
    DISCOVERY_TIMEOUT 60)
endfunction()

foreach(label unit analytic stability e2e)
  dem_test_suite(${label})
endforeach()
