#!/usr/bin/env bash
cd /work/ab
./ab.sh /work/ab/dem-ab /work/ab/spec_v1/specimen.h5 v1_D0_snap v1_burgers_creep --set run.snapshot_every=20000
./ab.sh /work/ab/dem-ab /work/ab/spec_v11/specimen.h5 f1b50mu05_D7_1e4 f1_bonds50_mu05 --set motion.local_damping=0.7 --set run.time=150 --set run.max_axial_strain=0.09
./ab.sh /work/ab/dem-ab /work/ab/spec_v4/specimen.h5 v4_D0 v4_breakage --set motion.local_damping=0
./ab.sh /work/ab/dem-ab /work/ab/spec_v4/specimen.h5 v4_D7 v4_breakage --set motion.local_damping=0.7
