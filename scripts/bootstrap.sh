#!/usr/bin/env bash
# bootstrap.sh -- install or reuse everything asphalt-dem needs to build and test.
#
#   1. Debian packages (compiler, cmake, HDF5, Eigen, GoogleTest, Google Benchmark,
#      toml++, CLI11, fmt, nlohmann-json, Python plotting) are installed with apt when missing.
#   2. Kokkos with the OpenMP + Serial backends is built from the packages/kokkos folder
#      of Debian's trilinos source package into a cache prefix outside the build tree
#      ($ASPHALT_DEM_CACHE, default ~/.cache/asphalt-dem), so `rm -rf build` keeps it.
#      When that is impossible it falls back to Debian's Serial-only Kokkos and says so.
#
# Prints the Kokkos prefix to use on its last line of stdout ("KOKKOS_ROOT=<dir>").
# A second run does nothing but checks and takes about a second.
set -euo pipefail

CACHE="${ASPHALT_DEM_CACHE:-${HOME:-/root}/.cache/asphalt-dem}"
KOKKOS_PREFIX="$CACHE/kokkos-openmp"
log() { echo "[bootstrap] $*" >&2; }

PACKAGES=(g++ cmake make ninja-build pkg-config libhdf5-dev libeigen3-dev libgtest-dev
  libgmock-dev libbenchmark-dev libtomlplusplus-dev libcli11-dev libfmt-dev nlohmann-json3-dev
  python3-matplotlib python3-h5py python3-numpy clang-format dpkg-dev xz-utils)

apt_updated=0
apt_update_once() {
  if [ "$apt_updated" = 0 ]; then
    log "apt-get update"
    apt-get update -qq >&2
    apt_updated=1
  fi
}

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" != 0 ]; then
    log "missing Debian packages: ${missing[*]} (run this script as root, or install them)"
    exit 1
  fi
  apt_update_once
  log "installing: ${missing[*]}"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

kokkos_config() { ls "$1"/lib*/cmake/Kokkos/KokkosConfig.cmake 2>/dev/null | head -n1; }

build_kokkos_openmp() {
  local work="$CACHE/trilinos-src"
  mkdir -p "$work/lists/partial" "$work/cache/archives/partial"
  local srclist="$work/sources.list"
  echo "deb-src http://deb.debian.org/debian bookworm main" > "$srclist"
  local aptopts=(-o "Dir::Etc::SourceList=$srclist" -o Dir::Etc::SourceParts=/dev/null
    -o "Dir::State::Lists=$work/lists" -o "Dir::Cache=$work/cache")
  local tarball
  tarball=$(ls "$work"/trilinos_*.orig.tar.* 2>/dev/null | head -n1 || true)
  if [ -z "$tarball" ]; then
    log "downloading Debian's trilinos source package (about 165 MB, once)"
    apt-get "${aptopts[@]}" update -qq >&2 || return 1
    (cd "$work" && apt-get "${aptopts[@]}" source --download-only trilinos >&2) || return 1
    tarball=$(ls "$work"/trilinos_*.orig.tar.* 2>/dev/null | head -n1 || true)
    [ -n "$tarball" ] || return 1
  fi
  local src="$work/kokkos-src"
  if [ ! -f "$src/CMakeLists.txt" ]; then
    log "extracting packages/kokkos from $(basename "$tarball")"
    rm -rf "$work/extract" && mkdir -p "$work/extract"
    tar xf "$tarball" -C "$work/extract" --wildcards '*/packages/kokkos/*' >&2 || return 1
    rm -rf "$src"
    mv "$(dirname "$(ls -d "$work"/extract/*/packages/kokkos/CMakeLists.txt)")" "$src"
    rm -rf "$work/extract"
  fi
  log "building Kokkos (OpenMP + Serial) into $KOKKOS_PREFIX"
  rm -rf "$work/kokkos-build"
  cmake -S "$src" -B "$work/kokkos-build" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_INSTALL_PREFIX="$KOKKOS_PREFIX" -DCMAKE_CXX_STANDARD=17 \
    -DKokkos_ENABLE_OPENMP=ON -DKokkos_ENABLE_SERIAL=ON -DBUILD_SHARED_LIBS=OFF \
    -DCMAKE_POSITION_INDEPENDENT_CODE=ON >&2 || return 1
  cmake --build "$work/kokkos-build" -j"$(nproc)" >&2 || return 1
  cmake --install "$work/kokkos-build" >&2 || return 1
  rm -rf "$work/kokkos-build"
}

if [ -z "$(kokkos_config "$KOKKOS_PREFIX")" ]; then
  if ! build_kokkos_openmp; then
    log "###################################################################"
    log "WARNING: could not build Kokkos with OpenMP from Debian's trilinos"
    log "source package. Falling back to Debian's libtrilinos-kokkos-dev,"
    log "which has the SERIAL backend only: the engine will run on ONE thread."
    log "###################################################################"
    if ! dpkg-query -W -f='${Status}' libtrilinos-kokkos-dev 2>/dev/null | grep -q "install ok installed"; then
      apt_update_once
      DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libtrilinos-kokkos-dev >&2
    fi
    echo "KOKKOS_ROOT=/usr"
    exit 0
  fi
fi
echo "KOKKOS_ROOT=$KOKKOS_PREFIX"
