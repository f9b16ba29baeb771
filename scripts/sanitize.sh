#!/usr/bin/env bash
# scripts/sanitize.sh -- the nightly AddressSanitizer + UndefinedBehaviorSanitizer target
# (issue 34; it exceeds CI's budget on two cores, README "Tests"). With the `debug` preset:
#   1. every scene of configs/smoke/ through `dem run` (`dem prepare` first where a scene
#      needs a specimen is not required: smoke scenes pack their own), two threads;
#   2. the `robustness` label: damaged specimens, run directories, guards, CLI bounds;
#   3. the fuzz pass of the scene and specimen readers (tests/fuzz/fuzz_readers.cpp) over
#      tests/fuzz/corpus, configs/smoke and configs/verification, DEM_FUZZ_SECONDS (600).
# Any sanitizer report aborts the step and the script (exit status not 0). Logs and run
# directories: build/debug/sanitize/.
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p build
kokkos_line="$(scripts/bootstrap.sh | tail -n 1)"
cmake --preset debug -DKokkos_ROOT="${kokkos_line#KOKKOS_ROOT=}" > build/configure-debug.log 2>&1 ||
  { cat build/configure-debug.log; exit 1; }
# Only what the three steps run (the whole debug build takes hours on two cores).
cmake --build --preset debug --target dem dem_robustness_tests dem_fuzz_readers
b=build/debug
out="$b/sanitize"
rm -rf "$out" && mkdir -p "$out"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:halt_on_error=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp"   # libhdf5's own leaks, see there
export OMP_WAIT_POLICY=passive OMP_PROC_BIND=false
t0=$SECONDS
for scene in configs/smoke/*.toml; do
  name="$(basename "$scene" .toml)"
  s=$SECONDS
  "$b/bin/dem" --threads 2 run "$scene" --out "$out/$name" > "$out/$name.log" 2>&1 ||
    { echo "sanitize: dem run $scene failed (exit $?), log $out/$name.log" >&2; tail -30 "$out/$name.log" >&2; exit 1; }
  echo "sanitize: $scene clean ($((SECONDS - s)) s)"
done
echo "sanitize: smoke scenes clean in $((SECONDS - t0)) s"
s=$SECONDS
(cd "$b" && ctest -L robustness -j2 --output-on-failure -E FuzzReaders) > "$out/robustness.log" 2>&1 ||
  { tail -40 "$out/robustness.log" >&2; exit 1; }
echo "sanitize: robustness label clean in $((SECONDS - s)) s ($(grep -o '[0-9]* tests passed' "$out/robustness.log" || true))"
s=$SECONDS
"$b/bin/dem_fuzz_readers" --corpus tests/fuzz/corpus --corpus configs/smoke \
  --corpus configs/verification --seconds "${DEM_FUZZ_SECONDS:-600}" --work "$out/fuzz" \
  --seed "${DEM_FUZZ_SEED:-1}"
echo "sanitize: fuzz pass clean in $((SECONDS - s)) s; all clean in $((SECONDS - t0)) s"
