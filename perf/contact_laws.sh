#!/usr/bin/env bash
# Cost per contact-update of the contact laws (SPEC 5; perf/README.md, "Contact laws"):
# linear, linear with bonds and Kc/Kt, default Burgers, modified Burgers, modified Burgers
# with the film factor, on the same prepared dense pack (the LAMMPS peer scene tiled to
# 1e4 and 1e5 balls), 2 threads; plus the plain linear scene on the engine before the
# bitumen laws ($BASELINE_REV) and on this engine with DEM_SIMD=OFF (the generic kernels
# every law uses) from the same pack, all measured in one invocation, round-robin.
#
#   perf/contact_laws.sh [REPS=3] [SIZES="10k 100k"]
#   BASELINE_REV=9cb02ee (default) | "" to skip; REUSE_PACKS=1; SKIP_BUILD=1
#
# Output: results/laws/laws.csv (every run), results/laws/laws.md (medians, the table).
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(dirname "$HERE")"
# Sources to build: a snapshot of HEAD by default, so edits in the working tree during a
# long measurement cannot leak into the binaries.
SRC="${SRC:-}"
REPS="${1:-3}"
SIZES="${2:-10k 100k}"
BASELINE_REV="${BASELINE_REV-9cb02ee}"
BUILD="${BUILD:-/tmp/build-laws}"
BUILD_BASE="${BUILD_BASE:-/tmp/build-laws-base}"
BUILD_GENERIC="${BUILD_GENERIC:-/tmp/build-laws-generic}"  # DEM_SIMD=OFF: the generic kernels
RESULTS="$HERE/results/laws"
WORK="$RESULTS/work"
SCENE="$ROOT/configs/bench/periodic_1k.toml"
THREADS=2
declare -A TILE=([10k]="[5,2,1]" [100k]="[5,5,4]")
declare -A STEPS=([10k]=2000 [100k]=200)
declare -A WARMUP=([10k]=200 [100k]=20)
log() { echo "[contact_laws $(date +%H:%M:%S)] $*" >&2; }

# Contact-level parameters matched to the peer scene's kn = 1e6 N/m (its timestep.fixed is
# 0.2 sqrt(m/kn), so Km = Ec = 1e6 keeps the same stability margin): Table 6.2 in MN/m.
NODAMP="--set contact.normal_damping=0 --set contact.shear_damping=0"
BONDS="--set bonds.enabled=true --set bonds.normal_strength=inf --set bonds.shear_strength=inf"
SETS="--set 'contact.burgers.tension={km=1e6,cm=1e7,kk=1e6,ck=5e6}' --set 'contact.burgers.shear={km=1e5,cm=1e6,kk=1e5,ck=5e5}'"
MODIFIED="$NODAMP $BONDS --set 'contact.model=\"burgers-modified\"' $SETS --set contact.burgers.compression_stiffness=1e6"
declare -A MEMBER=(
  [linear]=""
  [linear_bonds_kckt]="$NODAMP $BONDS --set material.kt=1e5"
  [burgers_default]="$NODAMP $BONDS --set 'contact.model=\"burgers\"' $SETS --set 'contact.burgers.compression={km=1e6,cm=1e7,kk=1e6,ck=5e6}'"
  [burgers_modified]="$MODIFIED"
  [burgers_modified_film]="$MODIFIED --set contact.film.enabled=true"
)
ORDER=(linear_before linear_generic linear linear_bonds_kckt burgers_default burgers_modified
  burgers_modified_film)

build() {  # src dir [cmake options]
  log "building dem_bench in $2 from $1"
  cmake -S "$1" -B "$2" -G Ninja -DCMAKE_BUILD_TYPE=Release -DDEM_BUILD_TESTS=OFF "${@:3}" \
    > "$2.configure.log" 2>&1 || { cat "$2.configure.log"; exit 1; }
  cmake --build "$2" -j2 --target dem_bench > "$2.build.log" 2>&1 || { tail -40 "$2.build.log"; exit 1; }
}
if [ "${SKIP_BUILD:-0}" != 1 ]; then
  if [ -z "$SRC" ]; then
    SRC="$BUILD.src"
    rm -rf "$SRC" && mkdir -p "$SRC"
    git -C "$ROOT" archive HEAD | tar -x -C "$SRC"
  fi
  build "$SRC" "$BUILD"
  build "$SRC" "$BUILD_GENERIC" -DDEM_SIMD=OFF
  if [ -n "$BASELINE_REV" ]; then
    rm -rf "$BUILD_BASE.src" && mkdir -p "$BUILD_BASE.src"
    git -C "$ROOT" archive "$BASELINE_REV" | tar -x -C "$BUILD_BASE.src"
    build "$BUILD_BASE.src" "$BUILD_BASE"
  fi
fi
[ -n "$BASELINE_REV" ] || ORDER=("${ORDER[@]:1}")

mkdir -p "$WORK/logs"
CSV="$RESULTS/laws.csv"
echo "rep,size,member,N,steps,seconds,pps,ns_per_contact_update,contacts_per_ball,bonds,model" > "$CSV"
{
  echo "date: $(date -Iseconds)"
  echo "engine: $(git -C "$ROOT" describe --always --dirty), baseline: ${BASELINE_REV:-none}"
  echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//'), $(nproc) cores, $THREADS threads"
} > "$RESULTS/laws.meta"
export OMP_PROC_BIND=spread OMP_PLACES=cores OMP_NUM_THREADS=$THREADS
for size in $SIZES; do
  pack="$WORK/pack$size.data"
  if [ "${REUSE_PACKS:-0}" != 1 ] || [ ! -s "$pack" ]; then
    log "preparing pack $size"
    "$BUILD/bin/dem_bench" --scene "$SCENE" --set "pack.tile=${TILE[$size]}" --threads $THREADS \
      --pack-only --write-lammps-data "$pack" > "$WORK/logs/prepare_$size.log"
  fi
done
for rep in $(seq 1 "$REPS"); do
  for size in $SIZES; do
    for m in "${ORDER[@]}"; do
      bin="$BUILD/bin/dem_bench"; args=""
      case "$m" in
        linear_before) bin="$BUILD_BASE/bin/dem_bench" ;;
        linear_generic) bin="$BUILD_GENERIC/bin/dem_bench" ;;
        *) args="${MEMBER[$m]}" ;;
      esac
      out="$WORK/logs/${m}_${size}_$rep.log"
      eval "\"$bin\" --scene \"$SCENE\" --threads $THREADS --read-lammps-data \"$WORK/pack$size.data\" \
        --warmup ${WARMUP[$size]} --steps ${STEPS[$size]} $args" > "$out" 2>&1 ||
        { cat "$out"; exit 1; }
      line=$(grep '^DEM_BENCH' "$out")
      get() { sed -n "s/.* $1=\([^ ]*\).*/\1/p" <<< " $line"; }
      ns=$(get ns_per_contact_update)
      if [ -z "$ns" ]; then  # the baseline binary does not print it
        ns=$(python3 -c "print($(get seconds)*1e9/($(get steps)*$(get contacts_per_ball)*$(get N)/2))")
      fi
      echo "$rep,$size,$m,$(get N),$(get steps),$(get seconds),$(get pps),$ns,$(get contacts_per_ball),$(get bonds),$(get model)" >> "$CSV"
      log "rep $rep $size $m: pps=$(get pps) ns/contact-update=$ns"
    done
  done
done
python3 "$HERE/contact_laws_table.py" "$CSV" | tee "$RESULTS/laws.md"
