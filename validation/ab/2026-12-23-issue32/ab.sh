#!/usr/bin/env bash
# A/B diagnosis runs of issue 32 (one factor at a time). Usage: ab.sh DEM SPEC NAME SCENE [--set k=v ...]
set -u
dem=$1; spec=$2; name=$3; scene=$4; shift 4
out=/work/ab/runs/$name
rm -rf "$out"; mkdir -p /work/ab/runs
start=$(date +%s)
OMP_WAIT_POLICY=passive OMP_PROC_BIND=false "$dem" run /work/main/configs/experiments/$scene.toml --specimen "$spec" --out "$out" --threads 1 "$@" > /work/ab/runs/$name.log 2>&1
rc=$?
echo "$name rc=$rc wall=$(( $(date +%s) - start ))s $*" >> /work/ab/done.txt
