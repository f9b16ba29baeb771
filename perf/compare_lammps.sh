#!/usr/bin/env bash
# compare_lammps.sh -- the engine against LAMMPS on the peer scene, in one invocation.
#
#   perf/compare_lammps.sh [REPS] [SIZES]        e.g.  perf/compare_lammps.sh 3 "1k 10k 100k 1M"
#
# 1. installs lammps / openmpi-bin / time when missing (apt-get);
# 2. builds dem_bench twice: -march=native ($BUILD, default /tmp/build-perf) and baseline
#    x86-64 flags, DEM_NATIVE=OFF ($BUILD_BASELINE, default /tmp/build-perf-baseline);
# 3. per size: prepares the pack once with dem_bench (random_pack + grow_and_settle, tiling the
#    1000-ball box of configs/bench/periodic_1k.toml) and writes it as a LAMMPS data file; LAMMPS
#    converts it to a restart (perf/lammps/in.fromdata.lmp) for the unchanged peer input
#    ../shared/peers/lammps/in.bench.lmp, and dem_bench reads the same data file back, so both
#    codes start the timed runs from identical positions and velocities (no contact history);
# 4. REPS rounds, round-robin over sizes and configurations:
#      ours native 1 thread, ours native 2 threads, ours baseline 2 threads,
#      LAMMPS 1 rank, LAMMPS 2 ranks (mpirun -np 2 --bind-to core);
#    warm-up W untimed steps, then S timed steps; throughput = N x S / time of the timed run
#    (ours: Engine::cycle(S) wall time; LAMMPS: the 2nd "Loop time" line);
# 5. raw rows -> perf/results/compare.csv, pack preparation -> perf/results/prepare.csv,
#    a Markdown table of medians on stdout and in perf/results/compare.md.
#
# Environment: RESULTS (default perf/results), SRC (engine source tree to build, default the
# checkout), CONFIGS (default "ours:native:1 ours:native:2 ours:baseline:2 lammps:-:1
# lammps:-:2"; ours:baseline:1 is also understood), WORK (packs and logs, default
# perf/results/work), REUSE_PACKS=1 (keep existing packs), SKIP_BUILD=1, STEPS_SCALE (multiplies
# the timed and warm-up steps, e.g. 0.1 for a quick try), PREP_THREADS (default 2), APPEND=1
# (add to compare.csv instead of starting it afresh), QUIET_WAIT / QUIET_BUSY / NOISY_FRACTION /
# NOISY_MIN_S / MAX_RETRY (shared-machine guards, see section 4).
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(cd "$HERE/.." && pwd)"
PEER="${PEER:-$ROOT/../shared/peers/lammps}"
[ -d "$PEER" ] || PEER=/work/shared/peers/lammps
REPS="${1:-3}"
SIZES="${2:-1k 10k 100k 1M}"
RESULTS="${RESULTS:-$ROOT/perf/results}"
WORK="${WORK:-$RESULTS/work}"
SRC="${SRC:-$ROOT}"  # engine source tree to build (e.g. a snapshot of a commit)
BUILD="${BUILD:-/tmp/build-perf}"
BUILD_BASELINE="${BUILD_BASELINE:-/tmp/build-perf-baseline}"
SCENE="$ROOT/configs/bench/periodic_1k.toml"
CONFIGS="${CONFIGS:-ours:native:1 ours:native:2 ours:baseline:2 lammps:-:1 lammps:-:2}"
STEPS_SCALE="${STEPS_SCALE:-1}"
PREP_THREADS="${PREP_THREADS:-2}"
CSV="$RESULTS/compare.csv"
PREP_CSV="$RESULTS/prepare.csv"
MPIRUN=(mpirun -np 2 --allow-run-as-root --bind-to core)

declare -A TILE=([1k]="[1,1,1]" [10k]="[5,2,1]" [100k]="[5,5,4]" [1M]="[10,10,10]")
declare -A NSTEPS=([1k]=100000 [10k]=10000 [100k]=1000 [1M]=100)
declare -A NWARM=([1k]=2000 [10k]=500 [100k]=100 [1M]=20)

log() { echo "[compare $(date +%H:%M:%S)] $*" >&2; }
scaled() { awk -v n="$1" -v s="$STEPS_SCALE" 'BEGIN{v=int(n*s+0.5); print (v<1?1:v)}'; }

# --- 1. tools ------------------------------------------------------------------------------
need=()
command -v lmp > /dev/null || need+=(lammps)
command -v mpirun > /dev/null || need+=(openmpi-bin)
[ -x /usr/bin/time ] || need+=(time)
if [ ${#need[@]} -gt 0 ]; then
  log "installing ${need[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get install -y "${need[@]}" || { apt-get update && apt-get install -y "${need[@]}"; }
fi

# --- 2. builds -----------------------------------------------------------------------------
if [ "${SKIP_BUILD:-0}" != 1 ]; then
  for spec in "$BUILD:ON" "$BUILD_BASELINE:OFF"; do
    dir="${spec%:*}" native="${spec##*:}"
    log "building dem_bench in $dir (DEM_NATIVE=$native)"
    cmake -S "$SRC" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DDEM_BUILD_TESTS=OFF \
      -DDEM_NATIVE="$native" > "$dir.configure.log" 2>&1 || { cat "$dir.configure.log"; exit 1; }
    cmake --build "$dir" -j2 --target dem_bench > "$dir.build.log" 2>&1 ||
      { tail -50 "$dir.build.log"; exit 1; }
  done
fi
declare -A BIN=([native]="$BUILD/bin/dem_bench" [baseline]="$BUILD_BASELINE/bin/dem_bench")

mkdir -p "$WORK/logs" "$RESULTS"
{
  echo "date: $(date -Iseconds)"
  echo "engine: $(git -C "$SRC" describe --always --dirty 2> /dev/null || cat "$SRC/SNAPSHOT" 2> /dev/null || echo unknown) ($SRC)"
  echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//'), $(nproc) cores"
  echo "lammps: $(lmp -h | grep -m1 'Large-scale' | sed 's/.*Simulator - //')"
  echo "mpi: $(mpirun --version | head -1)"
  echo "reps: $REPS, sizes: $SIZES, configs: $CONFIGS, steps scale: $STEPS_SCALE"
} > "$RESULTS/compare.meta"
cd "$WORK"
export OMP_NUM_THREADS=1

# --- 3. packs ------------------------------------------------------------------------------
[ -f "$PREP_CSV" ] || echo "label,N,threads,prepare_s,solid_fraction,coordination,date" > "$PREP_CSV"
for lab in $SIZES; do
  [ -n "${TILE[$lab]:-}" ] || { echo "unknown size $lab (1k 10k 100k 1M)" >&2; exit 2; }
  if [ "${REUSE_PACKS:-0}" = 1 ] && [ -s "pack$lab.data" ] && [ -s "pack$lab.restart" ]; then
    log "reusing pack$lab.data"
    continue
  fi
  log "preparing pack $lab (tile ${TILE[$lab]}, $PREP_THREADS threads)"
  OMP_NUM_THREADS=$PREP_THREADS OMP_PROC_BIND=spread OMP_PLACES=cores \
    "${BIN[native]}" --scene "$SCENE" --set "pack.tile=${TILE[$lab]}" --threads "$PREP_THREADS" \
    --pack-only --write-lammps-data "pack$lab.data" > "logs/prepare_$lab.log"
  line=$(grep '^DEM_PACK' "logs/prepare_$lab.log")
  get() { sed -n "s/.* $1=\([^ ]*\).*/\1/p" <<< "$line"; }
  echo "$lab,$(get N),$(get threads),$(get seconds),$(get solid_fraction),$(get coordination),$(date -Iseconds)" >> "$PREP_CSV"
  log "  $line"
  lmp -in "$ROOT/perf/lammps/in.fromdata.lmp" -var data "pack$lab.data" -var restart "pack$lab.restart" \
    -log "logs/fromdata_$lab.log" -screen none
done

# --- 4. timed runs -------------------------------------------------------------------------
# The machine may be shared: before each run wait (up to QUIET_WAIT s) until the other
# processes use less than QUIET_BUSY of one core over a 1 s window; after it, the CPU time
# spent by everything else during the run (foreign_cpu_s = machine busy time - the run's own
# user+sys time) is recorded, and a run where it exceeds NOISY_FRACTION of the run's wall time
# (and NOISY_MIN_S) is marked noisy and repeated (at most MAX_RETRY times). The table uses
# the quiet runs.
QUIET_WAIT="${QUIET_WAIT:-300}"
QUIET_BUSY="${QUIET_BUSY:-0.10}"
NOISY_FRACTION="${NOISY_FRACTION:-0.10}"
NOISY_MIN_S="${NOISY_MIN_S:-0.5}"  # process start-up accounting alone shows ~0.1 s
MAX_RETRY="${MAX_RETRY:-2}"
TCK=$(getconf CLK_TCK)
busy_jiffies() { awk '/^cpu /{print $2+$3+$4+$7+$8; exit}' /proc/stat; }
wait_quiet() {
  local t0=$SECONDS a b
  while :; do
    a=$(busy_jiffies); sleep 1; b=$(busy_jiffies)
    awk -v d=$((b - a)) -v t="$TCK" -v q="$QUIET_BUSY" 'BEGIN{exit !(d / t < q)}' && return 0
    if ((SECONDS - t0 > QUIET_WAIT)); then
      log "machine still busy after ${QUIET_WAIT}s ($(awk -v d=$((b - a)) -v t="$TCK" 'BEGIN{printf "%.2f", d/t}') cores): running anyway"
      return 0
    fi
  done
}

header="code,build,label,N,threads,rep,attempt,steps,warmup,seconds,pps,contacts_per_ball,pairs_per_ball,neigh_builds,rss_kB,wall_s,own_cpu_s,foreign_cpu_s,noisy,loadavg1,date"
if [ "${APPEND:-0}" = 1 ] && [ -f "$CSV" ]; then :; else echo "$header" > "$CSV"; fi

# Runs "$@" under /usr/bin/time per process (files $TIMES.*), sets WALL, OWN, FOREIGN, NOISY.
TIMES=""
measure() {
  local b0 b1 t0 t1
  rm -f "$TIMES".*
  b0=$(busy_jiffies) t0=$(date +%s.%N)
  "$@"
  t1=$(date +%s.%N) b1=$(busy_jiffies)
  WALL=$(awk -v a="$t0" -v b="$t1" 'BEGIN{printf "%.3f", b-a}')
  OWN=$(cat "$TIMES".* | awk '{s+=$2+$3} END{printf "%.2f", s}')
  RSS=$(cat "$TIMES".* | awk '{s+=$1} END{print s}')
  FOREIGN=$(awk -v d=$((b1 - b0)) -v t="$TCK" -v o="$OWN" 'BEGIN{printf "%.2f", d/t-o}')
  NOISY=$(awk -v f="$FOREIGN" -v w="$WALL" -v q="$NOISY_FRACTION" -v m="$NOISY_MIN_S" \
    'BEGIN{print (f > q*w && f > m) ? 1 : 0}')
}

run_ours() {  # build threads label rep attempt
  local build=$1 t=$2 lab=$3 rep=$4 att=$5 steps warm tag load out
  steps=$(scaled "${NSTEPS[$lab]}") warm=$(scaled "${NWARM[$lab]}")
  tag="ours_${build}_${lab}_t${t}_r${rep}_a${att}" out="logs/$tag.log"
  local bind=(OMP_PROC_BIND=false)
  [ "$t" -gt 1 ] && bind=(OMP_PROC_BIND=spread OMP_PLACES=cores)
  wait_quiet
  load=$(cut -d' ' -f1 /proc/loadavg)
  TIMES="logs/$tag.time"
  measure env OMP_NUM_THREADS="$t" "${bind[@]}" /usr/bin/time -f "%M %U %S" -o "$TIMES.0" \
    "${BIN[$build]}" --scene "$SCENE" --set "pack.tile=${TILE[$lab]}" --threads "$t" \
    --read-lammps-data "pack$lab.data" --warmup "$warm" --steps "$steps" > "$out"
  local line; line=$(grep '^DEM_BENCH' "$out")
  get() { sed -n "s/.* $1=\([^ ]*\).*/\1/p" <<< " $line"; }
  echo "ours,$build,$lab,$(get N),$t,$rep,$att,$steps,$warm,$(get seconds),$(get pps),$(get contacts_per_ball),$(get pairs_per_ball),$(get builds),$RSS,$WALL,$OWN,$FOREIGN,$NOISY,$load,$(date -Iseconds)" >> "$CSV"
  log "$tag: $(get seconds) s, $(get pps) pps, Z $(get contacts_per_ball), foreign cpu ${FOREIGN}s$([ "$NOISY" = 1 ] && echo ' NOISY')"
}

run_lammps() {  # ranks label rep attempt
  local np=$1 lab=$2 rep=$3 att=$4 steps warm tag load log
  steps=$(scaled "${NSTEPS[$lab]}") warm=$(scaled "${NWARM[$lab]}")
  tag="lammps_${lab}_np${np}_r${rep}_a${att}" log="logs/$tag.log"
  local args=(-in "$PEER/in.bench.lmp" -var restart "pack$lab.restart" -var nsteps "$steps"
              -var nwarm "$warm" -log "$log" -screen none)
  wait_quiet
  load=$(cut -d' ' -f1 /proc/loadavg)
  TIMES="logs/$tag.time"
  if [ "$np" = 1 ]; then
    measure /usr/bin/time -f "%M %U %S" -o "$TIMES.0" lmp "${args[@]}"
  else
    measure "${MPIRUN[@]}" sh -c '/usr/bin/time -f "%M %U %S" -o "$0.$OMPI_COMM_WORLD_RANK" "$@"' \
      "$TIMES" lmp "${args[@]}"
  fi
  local loop n z neigh builds pps
  loop=$(grep '^Loop time' "$log" | sed -n 2p | awk '{print $4}')
  n=$(grep BENCH_RESULT "$log" | tail -1 | sed 's/.*N=\([0-9]*\).*/\1/')
  z=$(grep BENCH_RESULT "$log" | tail -1 | sed 's/.*Z=\([0-9.]*\).*/\1/')
  neigh=$(grep '^Ave neighs/atom' "$log" | sed -n 2p | awk '{print $4}')
  builds=$(grep '^Neighbor list builds' "$log" | sed -n 2p | awk '{print $5}')
  pps=$(awk -v n="$n" -v s="$steps" -v t="$loop" 'BEGIN{printf "%.0f", n*s/t}')
  echo "lammps,-,$lab,$n,$np,$rep,$att,$steps,$warm,$loop,$pps,$z,$neigh,$builds,$RSS,$WALL,$OWN,$FOREIGN,$NOISY,$load,$(date -Iseconds)" >> "$CSV"
  log "$tag: $loop s, $pps pps, Z $z, foreign cpu ${FOREIGN}s$([ "$NOISY" = 1 ] && echo ' NOISY')"
}

for ((r = 1; r <= REPS; r++)); do
  for lab in $SIZES; do
    for c in $CONFIGS; do
      IFS=: read -r code build t <<< "$c"
      for ((a = 1; a <= MAX_RETRY + 1; a++)); do
        if [ "$code" = ours ]; then run_ours "$build" "$t" "$lab" "$r" "$a"; else run_lammps "$t" "$lab" "$r" "$a"; fi
        [ "$NOISY" = 1 ] || break
      done
    done
  done
done

# --- 5. table ------------------------------------------------------------------------------
{ sed 's/^/    /' "$RESULTS/compare.meta"; echo; python3 "$HERE/compare_table.py" "$CSV" --prepare "$PREP_CSV" --best; } |
  tee "$RESULTS/compare.md"
