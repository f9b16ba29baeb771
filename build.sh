#!/usr/bin/env bash
# build.sh -- the two entry points of the README.
#   ./build.sh run  [dem run arguments...]   install/build what is missing, build, run the
#                                            default scene (or the scene given)
#   ./build.sh test [ctest arguments...]     install/build what is missing, build, run the tests
# DEM_PRESET selects another CMake preset (default: openmp).
set -euo pipefail
cd "$(dirname "$0")"
preset="${DEM_PRESET:-openmp}"
action="${1:-run}"
[ $# -gt 0 ] && shift

kokkos_line="$(scripts/bootstrap.sh | tail -n 1)"
kokkos_root="${kokkos_line#KOKKOS_ROOT=}"

cmake --preset "$preset" -DKokkos_ROOT="$kokkos_root" > build-configure.log 2>&1 ||
  { cat build-configure.log; exit 1; }
cmake --build --preset "$preset"

case "$action" in
  run) exec "build/$preset/bin/dem" run "$@" ;;
  test) cd "build/$preset" && exec ctest --output-on-failure -j2 "$@" ;;
  build) ;;
  *) echo "usage: $0 run|test|build [arguments]" >&2; exit 2 ;;
esac
