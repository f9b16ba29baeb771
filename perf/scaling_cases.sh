# shellcheck shell=bash disable=SC2034
# The cases of the scaling study, sourced by scaling.sh and ab_bench.sh (ROOT: the repository):
# its two scenes, the tiles of the 1,000-ball pack for each size, the timed and warm-up steps
# per size (docs/performance.md), and how one case is run and its result line read.
declare -A SCENE=([linear]="$ROOT/configs/bench/periodic_1k.toml"
  [burgers_bonded]="$ROOT/configs/bench/burgers_bonded_1k.toml")
declare -A TILE=([1k]="[1,1,1]" [10k]="[5,2,1]" [100k]="[5,5,4]" [1m]="[10,10,10]")
declare -A STEPS=([1k]=20000 [10k]=2000 [100k]=200 [1m]=20)
declare -A WARMUP=([1k]=2000 [10k]=200 [100k]=20 [1m]=5)

# run_case BENCH SCENE SIZE THREADS PACK: dem_bench on one case, its output on stdout.
run_case() {
  OMP_NUM_THREADS=$4 "$1" --scene "${SCENE[$2]}" --threads "$4" --read-lammps-data "$5" \
    --warmup "${WARMUP[$3]}" --steps "${STEPS[$3]}"
}

# field NAME LINE: the value of NAME=value in a DEM_BENCH line.
field() { sed -n "s/.* $1=\([^ ]*\).*/\1/p" <<< " $2"; }
