// Helpers shared by the benchmark programs (perf/README.md): pack preparation exactly as
// `dem run` does it, the set-up of the main stage, and a LAMMPS data file (atom_style
// sphere) as the exchange format of a prepared pack, so that LAMMPS and the engine start
// the timed runs from identical positions and velocities.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/engine.hpp"
#include "protocol/pack_stage.hpp"
#include "protocol/timestep_choice.hpp"
#include "scene/scene.hpp"

namespace dem::bench {

struct PreparedPack {
  std::unique_ptr<Engine> engine;
  PackReport report;
  double seconds = 0;  // wall time of random_pack + grow_and_settle (tiling included)
};

// random_pack + grow_and_settle (which tiles by pack.tile), as src/run/run_scene.cpp does.
PreparedPack prepare_pack(const Scene& scene);

// The settled pack of the scene with pack.tile = [1, 1, 1], then Engine::replicate(tile):
// no settling after the copy (used by dem_bench_kernels, where only the state matters).
PreparedPack prepare_replicated(const Scene& scene, int nx, int ny, int nz);

// Writes the balls as a LAMMPS data file: atom_style sphere
//   Atoms:      id type diameter density x y z
//   Velocities: id vx vy vz wx wy wz
// with the box from Engine::box_lo / box_length. Doubles are written round-trip exact.
void write_lammps_data(const Engine& engine, double density, const std::string& path,
                       const std::string& comment);

// Reads a file written by write_lammps_data into a new engine with the scene's settings
// (the box comes from the file). Contact history starts empty, as in LAMMPS' read_data.
std::unique_ptr<Engine> read_lammps_data(const Scene& scene, const std::string& path);

// The main stage's set-up, as a run does it: the scene's contact model with its bonds
// (install_contact_model), the wall velocities and box strain rate of the "compress"
// protocol (CompressProtocol::begin) and the timestep (choose_timestep, not conservative).
TimestepChoice start_main_stage(Engine& engine, const Scene& scene);

// Ball density of the scene including density scaling (kg/m^3).
double scene_density(const Scene& scene);

}  // namespace dem::bench
