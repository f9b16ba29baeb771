#!/usr/bin/env bash
# run_batch.sh BATCH SPEC [extra --set ...]: every line "name scene args" of BATCH, 2 at a time.
batch=$1; spec=$2; shift 2
common=("$@")
while read -r name scene rest; do
  [ -z "$name" ] && continue
  while [ "$(jobs -r | wc -l)" -ge 2 ]; do sleep 2; done
  /work/ab/ab.sh /work/ab/dem-ab "$spec" "$name" "$scene" $rest "${common[@]}" &
done < "$batch"
wait
