#!/usr/bin/env bash
# scripts/smoke_results.sh DEM OUT -- the results of every smoke scene from one `dem` binary,
# for scripts/compare_runs.py (a change that must keep every result identical, issue 35):
# OUT/run/<scene>/ (`dem run`, history.h5, breaks.h5, summary.json) and OUT/prepare/<scene>/
# (`dem prepare`, specimen.h5) for each configs/smoke/*.toml that dem prepare accepts (the
# ones it refuses with exit 2, e.g. fixed placed balls or clumps, are skipped). One thread: the results do not
# depend on it.
set -euo pipefail
[[ $# -eq 2 ]] || { echo "usage: $0 DEM OUT" >&2; exit 2; }
dem="$(realpath "$1")"
out="$2"
cd "$(dirname "$0")/.."
mkdir -p "$out/run" "$out/prepare"
export OMP_WAIT_POLICY=passive
for scene in configs/smoke/*.toml; do
  name="$(basename "$scene" .toml)"
  rm -rf "$out/run/$name" "$out/prepare/$name"
  "$dem" --threads 1 run "$scene" --out "$out/run/$name" > "$out/run/$name.log" 2>&1 ||
    { echo "smoke_results: dem run $scene failed, log $out/run/$name.log" >&2; exit 1; }
  rc=0
  "$dem" --threads 1 prepare "$scene" --out "$out/prepare/$name" > "$out/prepare/$name.log" 2>&1 || rc=$?
  if [[ $rc -eq 2 ]]; then   # a scene dem prepare refuses (placed or fixed balls, clumps)
    rm -rf "$out/prepare/$name"
  elif [[ $rc -ne 0 ]]; then
    echo "smoke_results: dem prepare $scene failed (exit $rc), log $out/prepare/$name.log" >&2
    exit 1
  fi
done
echo "smoke_results: $(ls "$out/run" | grep -vc '\.log$') runs, $(ls "$out/prepare" | grep -vc '\.log$') specimens in $out"
