// Snapshots of a run for ParaView (run.snapshot_every): each one is its own HDF5 file
// DIR/snapshots/snap_NNNNNN.h5, written whole and renamed into place, and after each one
// DIR/snapshots.xdmf is rewritten (temporary file, rename) to list them all as a time series,
// so an interrupted run leaves a valid series. Each snapshot holds
//   balls/position (n, 3) m, radius (n) m, velocity (n, 3) m/s, spin (n, 3) rad/s (angular
//     velocity), clump (n) (-1: free ball),
//     contacts (n) (ball-ball and ball-wall contacts);
//   contacts/connectivity (m, 2) ball indices, force (m, 3) N on the second ball,
//     normal_force (m) N (positive in compression, negative in tension: force . n, n from the
//     first ball to the second), shear_force (m) N, bond (m) (0 none, 1 bonded, 2 broken,
//     3 removed), tension (m) (1 where normal_force < 0);
//   walls/point (w, 3) m, normal (w, 3), radius (w) m, active (w);
// and the numeric attributes time (s, float64) and step (int64). Velocities and spins are
// the engine's (half-step, SPEC 3). The XDMF file shows the balls as points (radius,
// velocity, spin, clump, contacts) and the contacts as two-node lines between ball centres.
// Host-only.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/engine.hpp"

namespace dem {

class SnapshotWriter {
 public:
  // Creates DIR/snapshots/ (its old snap_*.h5 files are removed).
  explicit SnapshotWriter(const std::string& run_dir);
  // Goes on after the first `kept` snapshots of a run directory (a resumed run): those are
  // read back for the XDMF series, later ones are removed.
  SnapshotWriter(const std::string& run_dir, int kept);
  void write(const Engine& engine);
  int count() const { return static_cast<int>(entries_.size()); }
  // Engine step of the latest snapshot (-1 before the first).
  std::int64_t last_step() const { return entries_.empty() ? -1 : entries_.back().step; }

 private:
  struct Entry {
    std::string file;  // relative to the run directory
    double time;
    std::int64_t step;
    int balls, contacts, walls;
  };
  void write_xdmf() const;
  std::string dir_;
  std::vector<Entry> entries_;
};

}  // namespace dem
