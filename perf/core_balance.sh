#!/usr/bin/env bash
# The 1,000-ball bonded Burgers scene on one and two threads, and two one-thread runs at
# once (one pinned to each core): on an even machine the last two take the same time, so a
# gap between them shows a core that is slower than the other (docs/performance.md).
#
#   perf/core_balance.sh [ROUNDS=3] [STEPS=20000]
#   BUILD=build/openmp (its bin/dem_bench); OTHER=path/to/another/dem_bench runs it too;
#   PACK=file (default perf/results/scaling/work/pack1k.data, written when missing)
set -euo pipefail
cd "$(dirname "$0")/.."
ROUNDS="${1:-3}"
STEPS="${2:-20000}"
BENCH="${BUILD:-build/openmp}/bin/dem_bench"
PACK="${PACK:-perf/results/scaling/work/pack1k.data}"
SCENE=configs/bench/burgers_bonded_1k.toml
export OMP_PROC_BIND=spread OMP_PLACES=cores
[ -x "$BENCH" ] || { echo "core_balance: no $BENCH (build it, or set BUILD)" >&2; exit 1; }
if [ ! -s "$PACK" ]; then
  mkdir -p "$(dirname "$PACK")"
  "$BENCH" --scene configs/bench/periodic_1k.toml --threads 2 --pack-only \
    --write-lammps-data "$PACK" > /dev/null
fi
# seconds of STEPS timed steps: one BENCH THREADS [env...]
one() {
  local bench=$1 threads=$2
  shift 2
  env OMP_NUM_THREADS="$threads" "$@" "$bench" --scene "$SCENE" --threads "$threads" \
    --read-lammps-data "$PACK" --warmup 2000 --steps "$STEPS" |
    sed -n 's/^DEM_BENCH .* seconds=\([^ ]*\) .*/\1/p'
}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "round,run,seconds"
for r in $(seq 1 "$ROUNDS"); do
  echo "$r,1 thread,$(one "$BENCH" 1)"
  echo "$r,2 threads,$(one "$BENCH" 2)"
  echo "$r,2 threads OMP_WAIT_POLICY=active,$(one "$BENCH" 2 OMP_WAIT_POLICY=active)"
  if [ -n "${OTHER:-}" ]; then
    echo "$r,1 thread (OTHER),$(one "$OTHER" 1)"
    echo "$r,2 threads (OTHER),$(one "$OTHER" 2)"
  fi
  one "$BENCH" 1 OMP_PLACES='{0}' > "$tmp/a" &
  one "$BENCH" 1 OMP_PLACES='{1}' > "$tmp/b" &
  wait
  echo "$r,1 thread on core 0 beside one on core 1,$(cat "$tmp/a")"
  echo "$r,1 thread on core 1 beside one on core 0,$(cat "$tmp/b")"
done
