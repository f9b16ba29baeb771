cmake_minimum_required(VERSION 3.20)
project(asphalt_dem VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Backends compiled into the engine (run-time choice among them: `dem run --backend`).
set(DEM_BACKENDS "Serial;OpenMP" CACHE STRING "Kokkos execution spaces the engine dispatches to")
option(DEM_NATIVE "Compile for the build machine's CPU (-march=native)" ON)
option(DEM_SIMD "CPU SIMD fast paths of the kernels (AVX-512 when the target has it)" ON)
option(DEM_BUILD_TESTS "Build the GoogleTest suites" ON)
set(DEM_PRECISION "double" CACHE STRING "Real of state and forces: double | float (sums stay double)")
set_property(CACHE DEM_PRECISION PROPERTY STRINGS double float)
option(DEM_BUILD_PERF "Build the Google Benchmark programs" ON)

# Kokkos: the OpenMP build made by scripts/bootstrap.sh lives in a cache prefix that
# survives `rm -rf build`; Debian's Serial-only package is the fallback.
if(NOT DEFINED Kokkos_ROOT AND NOT DEFINED ENV{Kokkos_ROOT})
  if(DEFINED ENV{ASPHALT_DEM_CACHE})
    set(Kokkos_ROOT "$ENV{ASPHALT_DEM_CACHE}/kokkos-openmp")
  else()
    set(Kokkos_ROOT "$ENV{HOME}/.cache/asphalt-dem/kokkos-openmp")
  endif()
endif()
find_package(Kokkos REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)

foreach(backend IN LISTS DEM_BACKENDS)
  string(TOUPPER ${backend} BACKEND_UPPER)
  if(NOT Kokkos_ENABLE_${BACKEND_UPPER} AND NOT Kokkos_DEVICES MATCHES "${BACKEND_UPPER}")
    message(WARNING "Kokkos at ${Kokkos_DIR} has no ${backend} backend: dropping it from DEM_BACKENDS")
    list(REMOVE_ITEM DEM_BACKENDS ${backend})
  endif()
endforeach()
if(NOT DEM_BACKENDS)
  message(FATAL_ERROR "no usable Kokkos backend among the requested DEM_BACKENDS")
endif()
message(STATUS "asphalt-dem backends: ${DEM_BACKENDS} (Kokkos ${Kokkos_VERSION})")
if(NOT "OpenMP" IN_LIST DEM_BACKENDS AND NOT "Cuda" IN_LIST DEM_BACKENDS)
  message(WARNING "#### asphalt-dem is built WITHOUT a parallel backend: runs use one thread ####")
endif()

# Bit-identical results need no fused multiply-add contraction (ARCHITECTURE.md, Kernels).
add_library(dem_flags INTERFACE)
# -fno-math-errno keeps sqrt one instruction (no errno branch); it changes no value.
target_compile_options(dem_flags INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off -fno-math-errno -Wall -Wextra>)
if(DEM_NATIVE AND NOT "Cuda" IN_LIST DEM_BACKENDS)
  target_compile_options(dem_flags INTERFACE $<$<CXX_COMPILER_ID:GNU,Clang>:-march=native>)
endif()
# A device backend keeps all state in device memory: one memory space for every compiled
# backend (kernels/types.hpp), and no host-only SIMD fast paths.
set(DEM_DEVICE_BACKENDS Cuda)
set(DEM_DEVICE_BUILD OFF)
foreach(backend IN LISTS DEM_DEVICE_BACKENDS)
  if(backend IN_LIST DEM_BACKENDS)
    set(DEM_DEVICE_BUILD ON)
  endif()
endforeach()
if(DEM_DEVICE_BUILD)
  list(LENGTH DEM_BACKENDS n_backends)
  if(n_backends GREATER 1)
    message(FATAL_ERROR "DEM_BACKENDS='${DEM_BACKENDS}': a device backend cannot share its "
                        "memory space with host backends; build it alone")
  endif()
  target_compile_definitions(dem_flags INTERFACE DEM_DEVICE_MEMORY=1)
endif()
if(NOT DEM_SIMD OR DEM_DEVICE_BUILD)
  target_compile_definitions(dem_flags INTERFACE DEM_NO_SIMD=1)
endif()
if(CMAKE_CXX_COMPILER MATCHES "nvcc_wrapper")
  # No fused multiply-add in device code either (same reason as -ffp-contract=off).
  target_compile_options(dem_flags INTERFACE --fmad=false)
  # fmt drops constexpr under nvcc but keeps consteval format strings, which then cannot be
  # evaluated (fmt 9, C++20): keep its constexpr functions constexpr.
  target_compile_definitions(dem_flags INTERFACE FMT_USE_CONSTEXPR=1)
endif()
if(DEM_PRECISION STREQUAL "float")
  target_compile_definitions(dem_flags INTERFACE DEM_SINGLE_PRECISION=1)
elseif(NOT DEM_PRECISION STREQUAL "double")
  message(FATAL_ERROR "DEM_PRECISION must be double or float, not '${DEM_PRECISION}'")
endif()
foreach(backend IN LISTS DEM_BACKENDS)
  string(TOUPPER ${backend} BACKEND_UPPER)
  target_compile_definitions(dem_flags INTERFACE DEM_BACKEND_${BACKEND_UPPER}=1)
endforeach()

# The default scene is embedded in the binary so `dem run` needs no argument.
# Editing configs/default.toml re-runs the configure step, so the binary never embeds a stale copy.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/configs/default.toml)
file(READ ${CMAKE_SOURCE_DIR}/configs/default.toml DEM_DEFAULT_SCENE_TOML)
configure_file(src/scene/default_scene.cpp.in ${CMAKE_BINARY_DIR}/generated/default_scene.cpp @ONLY)
find_package(Git QUIET)
# The commit a binary is built from (`dem info`, summary.json): re-read at every build.
set(DEM_VERSION_ARGS -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${CMAKE_BINARY_DIR}/generated/dem_version.hpp
    -DPROJECT_VERSION=${PROJECT_VERSION} -DGIT_EXECUTABLE=${GIT_EXECUTABLE})
execute_process(COMMAND ${CMAKE_COMMAND} ${DEM_VERSION_ARGS} -P ${CMAKE_SOURCE_DIR}/cmake/dem_version.cmake)
add_custom_target(dem_version COMMAND ${CMAKE_COMMAND} ${DEM_VERSION_ARGS} -P
                  ${CMAKE_SOURCE_DIR}/cmake/dem_version.cmake
                  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/dem_version.hpp VERBATIM)

add_library(dem_kernels INTERFACE)
target_include_directories(dem_kernels INTERFACE ${CMAKE_SOURCE_DIR})
target_link_libraries(dem_kernels INTERFACE Kokkos::kokkos dem_flags)

file(GLOB_RECURSE DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cpp)
if(CMAKE_CXX_COMPILER MATCHES "nvcc_wrapper")
  # Scene parsing is host-only and includes no Kokkos (ARCHITECTURE.md): the host compiler
  # builds it, since nvcc 13 cannot compile toml++ 3.3's table::for_each.
  file(GLOB DEM_SCENE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/scene/*.cpp)
  set_source_files_properties(${DEM_SCENE_SOURCES} PROPERTIES COMPILE_OPTIONS --host-only)
endif()
# The engine library and the `dem` executable on it; `kernels` carries the precision.
function(dem_engine core exe kernels)
  add_library(${core} STATIC ${ARGN} ${DEM_SOURCES} ${CMAKE_BINARY_DIR}/generated/default_scene.cpp)
  add_dependencies(${core} dem_version)
  target_include_directories(${core} PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/src
                             ${CMAKE_BINARY_DIR}/generated)
  target_link_libraries(${core} PUBLIC ${kernels} tomlplusplus::tomlplusplus fmt::fmt
                        Eigen3::Eigen HDF5::HDF5 nlohmann_json::nlohmann_json)
  target_compile_definitions(${core} PUBLIC DEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_executable(${exe} ${ARGN} drivers/dem.cpp)
  target_link_libraries(${exe} PRIVATE ${core} CLI11::CLI11)
  target_include_directories(${exe} PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_definitions(${exe} PRIVATE DEM_TOOLS_DIR="${CMAKE_SOURCE_DIR}/tools")
endfunction()
dem_engine(dem_core dem dem_kernels)
# The float engine beside the double one, for scenes with run.precision = "float" (src/run/
# precision.hpp): not built by default, `cmake --build build/openmp --target dem-float`.
if(DEM_PRECISION STREQUAL "double")
  add_library(dem_kernels_float INTERFACE)
  target_link_libraries(dem_kernels_float INTERFACE dem_kernels)
  target_compile_definitions(dem_kernels_float INTERFACE DEM_SINGLE_PRECISION=1)
  dem_engine(dem_core_float dem-float dem_kernels_float EXCLUDE_FROM_ALL)
endif()

if(DEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DEM_BUILD_PERF)
  add_subdirectory(perf)
endif()
