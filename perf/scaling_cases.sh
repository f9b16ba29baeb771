# shellcheck shell=bash
# The cases of the scaling study, sourced by scaling.sh and ab_bench.sh (ROOT: the repository):
# its two scenes, the tiles of the 1,000-ball pack for each size, and the timed and warm-up
# steps per size (docs/performance.md).
# shellcheck disable=SC2034 # used by the scripts that source this file
declare -A SCENE=([linear]="$ROOT/configs/bench/periodic_1k.toml"
  [burgers_bonded]="$ROOT/configs/bench/burgers_bonded_1k.toml")
# shellcheck disable=SC2034
declare -A TILE=([1k]="[1,1,1]" [10k]="[5,2,1]" [100k]="[5,5,4]" [1m]="[10,10,10]")
# shellcheck disable=SC2034
declare -A STEPS=([1k]=20000 [10k]=2000 [100k]=200 [1m]=20)
# shellcheck disable=SC2034
declare -A WARMUP=([1k]=2000 [10k]=200 [100k]=20 [1m]=5)
