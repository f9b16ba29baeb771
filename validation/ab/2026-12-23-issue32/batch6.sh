#!/usr/bin/env bash
# SPEC 8 gauge-thickness study on V1 (damping 0.7 scene of 969a0bf), one trajectory read by three bands
cd /work/ab
for g in 0.1 0.8 1.0; do
  ./ab.sh /work/ab/dem-ab /work/ab/spec_v1/specimen.h5 v1_D7_gauge$g v1_burgers_creep --set run.gauge_thickness=$g --set run.time=10 &
done
wait
