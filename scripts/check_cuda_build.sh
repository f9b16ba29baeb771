#!/usr/bin/env bash
# check_cuda_build.sh -- compile-only check of the `cuda` preset (needs nvcc, no GPU).
#
#   1. Uses the CUDA-enabled Kokkos in $KOKKOS_CUDA_ROOT when given; otherwise builds one,
#      once, into $ASPHALT_DEM_CACHE/kokkos-cuda (default ~/.cache/asphalt-dem) from the
#      Kokkos 3.4.01 sources that scripts/bootstrap.sh extracts from Debian's trilinos source
#      package. Kokkos 3.4 predates CUDA 13, so a copy of those sources (kokkos-src-cuda, in
#      the cache, never in this repository) gets four small patches first; docs/gpu.md says
#      what each does and why.
#   2. Configures build/cuda with `cmake --preset cuda` and builds it with `ninja -k 0`, so
#      every translation unit is tried even when one fails.
#   3. Prints how many translation units compiled, which failed, and which targets linked.
#
# `scripts/check_cuda_build.sh kokkos` stops after step 1 (prints the Kokkos prefix).
#
# Environment: KOKKOS_ARCH (Kokkos' architecture option, default AMPERE80) and CUDA_SM (the
# matching nvcc architecture, derived for the common ones), JOBS (default 2). Builds run
# under `nice -n $NICE` (default 19); logs go to build/cuda-check/*.log. Exit status 0 when everything built.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
CACHE="${ASPHALT_DEM_CACHE:-${HOME:-/root}/.cache/asphalt-dem}"
JOBS="${JOBS:-2}"
NICE="${NICE:-19}"
KOKKOS_ARCH="${KOKKOS_ARCH:-AMPERE80}"
LOGS="$ROOT/build/cuda-check"
mkdir -p "$LOGS"
log() { echo "[check_cuda_build] $*" >&2; }

if ! command -v nvcc > /dev/null; then
  [ -x /usr/local/cuda/bin/nvcc ] || { log "nvcc not found (PATH, /usr/local/cuda/bin)"; exit 1; }
  export PATH="/usr/local/cuda/bin:$PATH"
fi
if [ -z "${CUDA_SM:-}" ]; then
  case "$KOKKOS_ARCH" in
    TURING75) CUDA_SM=sm_75 ;;
    AMPERE80) CUDA_SM=sm_80 ;;
    AMPERE86) CUDA_SM=sm_86 ;;
    ADA89) CUDA_SM=sm_89 ;;
    HOPPER90) CUDA_SM=sm_90 ;;
    *) log "set CUDA_SM (e.g. sm_80) for KOKKOS_ARCH=$KOKKOS_ARCH"; exit 1 ;;
  esac
fi
log "$(nvcc --version | grep -m1 release)"

# Applies `perl -0pe` substitution $2 to file $1 and fails unless it changed the file.
patch_file() {
  local before
  before=$(md5sum < "$1")
  perl -0pi -e "$2" "$1"
  [ "$(md5sum < "$1")" != "$before" ] || { log "patch did not apply to $1: $2"; exit 1; }
}

build_kokkos_cuda() {
  local src="$CACHE/trilinos-src/kokkos-src"
  local copy="$CACHE/kokkos-src-cuda"
  local prefix="$CACHE/kokkos-cuda"
  if [ ! -f "$src/CMakeLists.txt" ]; then
    log "no Kokkos sources in $src: run scripts/bootstrap.sh first (it extracts them)"
    exit 1
  fi
  grep -q 'Kokkos_VERSION_MAJOR 3' "$src/CMakeLists.txt" ||
    { log "$src is not Kokkos 3.x; give KOKKOS_CUDA_ROOT instead"; exit 1; }
  log "patching a copy of $src into $copy"
  rm -rf "$copy"
  cp -a "$src" "$copy"
  # (1) CUDA 13 dropped sm_35: nvcc_wrapper's default architecture (used by CMake's compiler
  #     probe, which passes none) must be one this nvcc supports.
  patch_file "$copy/bin/nvcc_wrapper" "s/^default_arch=\"sm_35\"/default_arch=\"$CUDA_SM\"/m"
  # (2) Kokkos 3.4's nvcc_wrapper hands -std=c++20 to the host compiler only, so nvcc itself
  #     parses C++17: accept it like -std=c++17.
  patch_file "$copy/bin/nvcc_wrapper" \
    's/^  --std=c\+\+17\|-std=c\+\+17\)$/  --std=c++17|-std=c++17|--std=c++20|-std=c++20)/m'
  # (3) CUDA 13's cuda_fp16.h no longer fits Kokkos 3.4's half_t wrapper: use Kokkos' own
  #     float-based half_t fallback (nothing in asphalt-dem uses half precision).
  patch_file "$copy/core/src/Cuda/Kokkos_Cuda_Half.hpp" \
    's/(defined\(KOKKOS_ARCH_MAXWELL52\)\))\n#include <cuda_fp16.h>/$1 && \\\n    (CUDA_VERSION < 13000)\n#include <cuda_fp16.h>/'
  # (4) CUDA 13's cudaMemPrefetchAsync takes a cudaMemLocation and flags, not a device id.
  patch_file "$copy/core/src/Cuda/Kokkos_CudaSpace.cpp" \
    's/(    CUDA_SAFE_CALL\(cudaMemPrefetchAsync\(ptr, bytes, space.cuda_device\(\),\n\s*space.cuda_stream\(\)\)\);\n)/#if CUDA_VERSION >= 13000\n    cudaMemLocation location{};\n    location.type = cudaMemLocationTypeDevice;\n    location.id   = space.cuda_device();\n    CUDA_SAFE_CALL(\n        cudaMemPrefetchAsync(ptr, bytes, location, 0, space.cuda_stream()));\n#else\n$1#endif\n/'
  log "building Kokkos (CUDA $CUDA_SM + Serial) into $prefix; log: $LOGS/kokkos-*.log"
  local build="$CACHE/kokkos-cuda-build"
  rm -rf "$build"
  nice -n "$NICE" cmake -S "$copy" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_INSTALL_PREFIX="$prefix" -DCMAKE_CXX_COMPILER="$copy/bin/nvcc_wrapper" \
    -DCMAKE_CXX_STANDARD=17 -DKokkos_ENABLE_CUDA=ON -DKokkos_ENABLE_CUDA_LAMBDA=ON \
    -DKokkos_ENABLE_SERIAL=ON "-DKokkos_ARCH_$KOKKOS_ARCH=ON" -DBUILD_SHARED_LIBS=OFF \
    -DCMAKE_POSITION_INDEPENDENT_CODE=ON > "$LOGS/kokkos-configure.log" 2>&1 ||
    { log "Kokkos configure failed: $LOGS/kokkos-configure.log"; exit 1; }
  nice -n "$NICE" cmake --build "$build" -j"$JOBS" > "$LOGS/kokkos-build.log" 2>&1 ||
    { log "Kokkos build failed: $LOGS/kokkos-build.log"; exit 1; }
  cmake --install "$build" > "$LOGS/kokkos-install.log" 2>&1
  rm -rf "$build"
}

if [ -n "${KOKKOS_CUDA_ROOT:-}" ]; then
  kokkos="$KOKKOS_CUDA_ROOT"
else
  kokkos="$CACHE/kokkos-cuda"
  ls "$kokkos"/lib*/cmake/Kokkos/KokkosConfig.cmake > /dev/null 2>&1 || build_kokkos_cuda
fi
log "Kokkos $(sed -n 's/^set(PACKAGE_VERSION "\(.*\)")$/\1/p' "$kokkos"/lib*/cmake/Kokkos/KokkosConfigVersion.cmake) in $kokkos"
if [ "${1:-}" = kokkos ]; then
  echo "$kokkos"
  exit 0
fi

log "configuring build/cuda (cmake --preset cuda); log: $LOGS/configure.log"
Kokkos_ROOT="$kokkos" cmake --preset cuda > "$LOGS/configure.log" 2>&1 ||
  { tail -n 30 "$LOGS/configure.log"; exit 1; }
log "building build/cuda with ninja -k 0 (slow: nvcc, $JOBS jobs); log: $LOGS/build.log"
build_rc=0
nice -n "$NICE" cmake --build build/cuda -j"$JOBS" -- -k 0 > "$LOGS/build.log" 2>&1 || build_rc=$?

# What compiled: every translation unit of the compilation database that has its object.
/usr/bin/python3 - "$ROOT/build/cuda" "$LOGS/build.log" << 'EOF'
import json, os, re, sys
build, log = sys.argv[1], sys.argv[2]
units = json.load(open(os.path.join(build, "compile_commands.json")))
done, missing = [], []
for u in units:
    obj = re.search(r"-o (\S+\.o)", u["command"]).group(1)
    path = obj if os.path.isabs(obj) else os.path.join(u["directory"], obj)
    (done if os.path.exists(path) else missing).append(os.path.relpath(u["file"], os.path.dirname(os.path.dirname(build))))
host = sum("--host-only" in u["command"] for u in units)
print(f"translation units: {len(done)} of {len(units)} compiled ({host} of them by the host compiler)")
failed = sorted(set(re.findall(r"^FAILED: (\S+)", open(log).read(), re.M)))
for f in failed:
    print(f"  FAILED  {f}")
for m in sorted(missing):
    print(f"  not compiled  {m}")
EOF
echo "linked targets:"
for t in build/cuda/libdem_core.a build/cuda/bin/*; do
  [ -e "$t" ] && echo "  $t"
done
if [ "$build_rc" != 0 ]; then
  log "build failed (rc $build_rc): the errors are in $LOGS/build.log"
  grep -E ': error|FAILED:' "$LOGS/build.log" | head -n 20 >&2
fi
exit "$build_rc"
