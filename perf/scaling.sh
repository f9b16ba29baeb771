#!/usr/bin/env bash
# Strong scaling (1 -> 2 threads) and weak scaling (1e3 -> 1e6 balls) of the linear peer scene
# (configs/bench/periodic_1k.toml) and the modified-Burgers bonded scene
# (configs/bench/burgers_bonded_1k.toml): time per particle-step, the 2-thread speed-up,
# steps per second and memory per ball (docs/performance.md). One pack per size, written
# once and read by every run; runs round-robin over scenes, sizes and thread counts.
#
#   perf/scaling.sh [REPS=3] [SIZES="1k 10k 100k 1m"]
#   BUILD=/tmp/build-scaling (dem_bench from a snapshot of HEAD); SKIP_BUILD=1; REUSE_PACKS=1
#
# Output: results/scaling/scaling.csv (every run), scaling.md (medians: the tables).
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(dirname "$HERE")"
REPS="${1:-3}"
SIZES="${2:-1k 10k 100k 1m}"
BUILD="${BUILD:-/tmp/build-scaling}"
RESULTS="$HERE/results/scaling"
WORK="$RESULTS/work"
# shellcheck source=perf/scaling_cases.sh
source "$HERE/scaling_cases.sh"
log() { echo "[scaling $(date +%H:%M:%S)] $*" >&2; }

if [ "${SKIP_BUILD:-0}" != 1 ]; then
  src="$BUILD.src"
  rm -rf "$src" && mkdir -p "$src"
  git -C "$ROOT" archive HEAD | tar -x -C "$src"
  log "building dem_bench in $BUILD"
  cmake -S "$src" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DDEM_BUILD_TESTS=OFF \
    > "$BUILD.configure.log" 2>&1 || { cat "$BUILD.configure.log"; exit 1; }
  cmake --build "$BUILD" -j2 --target dem_bench > "$BUILD.build.log" 2>&1 ||
    { tail -40 "$BUILD.build.log"; exit 1; }
fi
mkdir -p "$WORK/logs"
CSV="$RESULTS/scaling.csv"
echo "rep,scene,size,threads,N,steps,seconds,pps,contacts_per_ball,builds,peak_rss_bytes,rss_bytes,ball_bytes,contact_bytes" > "$CSV"
{
  echo "date: $(date -Iseconds)"
  echo "engine: $(git -C "$ROOT" describe --always --dirty)"
  echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//'), $(nproc) cores"
} > "$RESULTS/scaling.meta"
export OMP_PROC_BIND=spread OMP_PLACES=cores
for size in $SIZES; do
  pack="$WORK/pack$size.data"
  if [ "${REUSE_PACKS:-0}" != 1 ] || [ ! -s "$pack" ]; then
    log "preparing pack $size"
    "$BUILD/bin/dem_bench" --scene "${SCENE[linear]}" --set "pack.tile=${TILE[$size]}" \
      --threads 2 --pack-only --write-lammps-data "$pack" > "$WORK/logs/prepare_$size.log"
  fi
done
for rep in $(seq 1 "$REPS"); do
  for size in $SIZES; do
    for scene in linear burgers_bonded; do
      for threads in 1 2; do
        out="$WORK/logs/${scene}_${size}_t${threads}_$rep.log"
        run_case "$BUILD/bin/dem_bench" "$scene" "$size" "$threads" "$WORK/pack$size.data" \
          > "$out" 2>&1 || { cat "$out"; exit 1; }
        line=$(grep '^DEM_BENCH' "$out")
        get() { field "$1" "$line"; }
        echo "$rep,$scene,$size,$threads,$(get N),$(get steps),$(get seconds),$(get pps),$(get contacts_per_ball),$(get builds),$(get peak_rss_bytes),$(get rss_bytes),$(get ball_bytes),$(get contact_bytes)" >> "$CSV"
        log "rep $rep $scene $size t$threads: pps=$(get pps) rss=$(get peak_rss_bytes)"
      done
    done
  done
done
python3 "$HERE/scaling_table.py" "$CSV" | tee "$RESULTS/scaling.md"
