#!/usr/bin/env bash
# Hardware counters per particle-step of the timed steps alone: two dem_bench runs of one
# pack that differ only in the number of timed steps, so the difference of their counts is
# what those extra steps cost (reading the pack and the first neighbour list cancel out).
# Compares the step's work (instructions) with its cycles and where its data came from, at
# the sizes of the weak-scaling study (docs/performance.md).
#
#   perf/step_counters.sh SCENE PACK STEPS_A STEPS_B [THREADS=1]
#   e.g. perf/step_counters.sh configs/bench/periodic_1k.toml pack1m.data 10 50
#   BUILD=build/openmp (its bin/dem_bench); EVENTS=comma-separated perf events (default:
#   cycles, instructions and, on AMD Zen, the L1 fills from L2 and from DRAM)
#
# Needs `perf` (Debian package linux-perf) with hardware counters (a VM may lack them).
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 4 ] || { sed -n '2,12p' "$0" >&2; exit 2; }
SCENE=$1 PACK=$2 STEPS_A=$3 STEPS_B=$4 THREADS=${5:-1}
BENCH="${BUILD:-build/openmp}/bin/dem_bench"
[ -x "$BENCH" ] || { echo "step_counters: no $BENCH (build it, or set BUILD)" >&2; exit 1; }
command -v perf > /dev/null || { echo "step_counters: perf not found (apt install linux-perf)" >&2; exit 1; }
[ "$STEPS_B" -gt "$STEPS_A" ] || { echo "step_counters: STEPS_B must exceed STEPS_A" >&2; exit 2; }
zen="ls_dmnd_fills_from_sys.lcl_l2,ls_dmnd_fills_from_sys.mem_io_local,ls_hw_pf_dc_fills.mem_io_local"
if [ -z "${EVENTS:-}" ]; then
  EVENTS="cycles,instructions"
  case "$(perf list 2> /dev/null)" in *ls_dmnd_fills_from_sys.mem_io_local*) EVENTS="$EVENTS,$zen" ;; esac
fi
export OMP_PROC_BIND=spread OMP_PLACES=cores OMP_NUM_THREADS="$THREADS"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# run STEPS: perf counts in $tmp/STEPS.csv, the bench line in $tmp/STEPS.out
run() {
  perf stat -x, -e "$EVENTS" -o "$tmp/$1.csv" "$BENCH" --scene "$SCENE" --threads "$THREADS" \
    --read-lammps-data "$PACK" --warmup 2 --steps "$1" > "$tmp/$1.out"
}
run "$STEPS_A"
run "$STEPS_B"
field() { sed -n "s/^DEM_BENCH.* $1=\([^ ]*\).*/\1/p" "$2"; }
n=$(field N "$tmp/$STEPS_B.out")
sa=$(field seconds "$tmp/$STEPS_A.out")
sb=$(field seconds "$tmp/$STEPS_B.out")
python3 - "$tmp/$STEPS_A.csv" "$tmp/$STEPS_B.csv" "$n" "$((STEPS_B - STEPS_A))" "$sa" "$sb" << 'EOF'
import sys
def counts(path):
    out = {}
    for line in open(path):
        f = line.strip().split(",")
        if len(f) > 2 and not line.startswith("#"):
            out[f[2]] = float(f[0]) if f[0].replace(".", "").isdigit() else None
    return out
a, b = counts(sys.argv[1]), counts(sys.argv[2])
ps = float(sys.argv[3]) * int(sys.argv[4])
print(f"balls {int(float(sys.argv[3]))}, {sys.argv[4]} extra steps: "
      f"{(float(sys.argv[6]) - float(sys.argv[5])) / ps * 1e9:.1f} ns per particle-step (wall)")
for name in b:
    if a.get(name) is None or b[name] is None:
        print(f"{name}: not counted")
    else:
        print(f"{name}: {(b[name] - a[name]) / ps:.2f} per particle-step")
if a.get("cycles") and a.get("instructions"):
    print(f"instructions per cycle: {(b['instructions'] - a['instructions']) / (b['cycles'] - a['cycles']):.2f}")
EOF
