#!/usr/bin/env bash
# Interleaved A/B timing of two dem_bench builds (or one build with and without an
# environment switch) on the packs of perf/scaling.sh. Each round runs A then B on every
# scene, size and thread count, so a machine whose speed drifts within minutes
# (docs/performance.md) slows both alike; judge by the medians and minima over rounds.
#
#   perf/ab_bench.sh BENCH_A BENCH_B [ROUNDS=3] [SIZES="10k 1m"] [SCENES="linear burgers_bonded"]
#   THREADS="1 2"; PACKS=dir of pack<size>.data (default results/scaling/work, as scaling.sh
#   writes them); ENV_A / ENV_B="NAME=value ..." for one side only
#
# Output: results/ab/ab.csv (every run), then the table of ab_table.py.
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(dirname "$HERE")"
[ $# -ge 2 ] || { sed -n '2,11p' "$0" >&2; exit 2; }
declare -A BENCH=([A]="$1" [B]="$2")
declare -A EXTRA=([A]="${ENV_A:-}" [B]="${ENV_B:-}")
ROUNDS="${3:-3}" SIZES="${4:-10k 1m}" SCENES="${5:-linear burgers_bonded}"
THREADS="${THREADS:-1 2}"
PACKS="${PACKS:-$HERE/results/scaling/work}"
# shellcheck source=perf/scaling_cases.sh
source "$HERE/scaling_cases.sh"
for side in A B; do
  [ -x "${BENCH[$side]}" ] || { echo "ab_bench: BENCH_$side '${BENCH[$side]}' is not an executable" >&2; exit 2; }
done
for size in $SIZES; do
  [ -n "${STEPS[$size]:-}" ] || { echo "ab_bench: size '$size' is not one of 1k 10k 100k 1m" >&2; exit 2; }
  [ -s "$PACKS/pack$size.data" ] || { echo "ab_bench: no $PACKS/pack$size.data (write it with perf/scaling.sh or dem_bench --pack-only)" >&2; exit 2; }
done
for scene in $SCENES; do
  [ -n "${SCENE[$scene]:-}" ] || { echo "ab_bench: scene '$scene' is not linear or burgers_bonded" >&2; exit 2; }
done
OUT="$HERE/results/ab"
mkdir -p "$OUT"
CSV="$OUT/ab.csv"
echo "round,side,scene,size,threads,N,steps,seconds,pps" > "$CSV"
export OMP_PROC_BIND=spread OMP_PLACES=cores
for round in $(seq 1 "$ROUNDS"); do
  for size in $SIZES; do
    for scene in $SCENES; do
      for threads in $THREADS; do
        for side in A B; do
          # The side's NAME=value words exported in a subshell, for its run only.
          # shellcheck disable=SC2086
          line=$( ([ -z "${EXTRA[$side]}" ] || export ${EXTRA[$side]}
            run_case "${BENCH[$side]}" "$scene" "$size" "$threads" "$PACKS/pack$size.data") 2>&1 |
            grep '^DEM_BENCH') ||
            { echo "ab_bench: BENCH_$side gave no DEM_BENCH line ($scene $size, threads=$threads)" >&2; exit 1; }
          get() { field "$1" "$line"; }
          echo "$round,$side,$scene,$size,$threads,$(get N),$(get steps),$(get seconds),$(get pps)" >> "$CSV"
        done
      done
    done
  done
  echo "[ab_bench $(date +%H:%M:%S)] round $round of $ROUNDS done" >&2
done
python3 "$HERE/ab_table.py" "$CSV"
