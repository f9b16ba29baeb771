// The keys of the main stage and the integration: [run], [motion], [timestep], [neighbour],
// [domain] (scene_schema.hpp).
#include "scene/scene_schema.hpp"

namespace dem::scene_schema {

using namespace scene_detail;  // the ranges

// The precision a build runs at is fixed when it is compiled (run/precision.hpp); the scene
// library is compiled with the engine's DEM_SINGLE_PRECISION.
#ifdef DEM_SINGLE_PRECISION
#define DEM_BUILD_PRECISION "float"
#else
#define DEM_BUILD_PRECISION "double"
#endif

std::string_view build_precision() { return DEM_BUILD_PRECISION; }

const TableSchema<RunSettings>& run_schema() {
  using S = RunSettings;
  static const TableSchema<S> schema{
      "run",
      "9",
      {
          {.name = "name",
           .field = &S::name,
           .spec = "-",
           .brief = "run name",
           .meaning = "name of the run"},
          {.name = "protocol",
           .field = &S::protocol,
           .choices = {"compress", "cycle"},
           .brief = "\"compress\" (walls/box as prescribed) | \"cycle\"",
           .meaning =
               "protocol of the main stage (src/protocol/protocol_registry.cpp): `compress` "
               "(walls and box move as prescribed, or follow their servo stresses: "
               "compression, uniaxial and triaxial creep) or `cycle` (every boundary held "
               "where it is: relaxation or settling; a scene that also sets a wall velocity, "
               "servo stress, wall removal, box strain rate or `run.deviator_stress` is "
               "refused)"},
          {.name = "steps",
           .field = &S::steps,
           .unit = "steps",
           .min = 0,
           .brief = "length of the main stage (0: use time)",
           .meaning = "steps of the main stage (0: use `time`)"},
          {.name = "time",
           .field = &S::time,
           .unit = "s",
           .range = kNonNegative,
           .brief = "simulated time of the main stage (0: use steps)",
           .meaning = "simulated time of the main stage (0: use `steps`)"},
          {.name = "max_axial_strain",
           .field = &S::max_axial_strain,
           .range = kUnitBelowOne,
           .brief = "stop when |platen strain| reaches this (0: off)",
           .meaning = "stop when the platen axial strain magnitude reaches this (0: off)"},
          {.name = "max_distortional_strain",
           .field = &S::max_distortional_strain,
           .range = kUnitBelowOne,
           .spec = "8",
           .brief = "stop when the sample's |E| reaches this (0: off)",
           .meaning = "stop at the first history record where the magnitude of the sample's "
                      "distortional strain E = e33 - H/3 (Eq. 5.18, from the platens and the "
                      "radial gauges) reaches this; needs both platens and gauge balls (a "
                      "scene without them is refused); 0: off"},
          {.name = "history_every",
           .field = &S::history_every,
           .unit = "steps",
           .min = 1,
           .spec = "8",
           .brief = "between history records",
           .meaning = "steps between history records"},
          {.name = "snapshot_every",
           .field = &S::snapshot_every,
           .unit = "steps",
           .min = 0,
           .spec = "-",
           .brief = "between snapshots (DIR/snapshots.xdmf; 0: none)",
           .meaning = "ParaView snapshots (`DIR/snapshots.xdmf`, docs/snapshots.md) at the start, "
                      "at the first history record after every this many steps and at the end; "
                      "0: none"},
          {.name = "max_kinetic_growth",
           .field = &S::max_kinetic_growth,
           .range = kNonNegative,
           .spec = "-",
           .brief =
               "stop when the kinetic energy exceeds the stored one after growing this many times",
           .meaning =
               "stability guard: the run stops (exit status 3, `status = \"unstable\"`) when the "
               "kinetic energy exceeds the elastic energy stored in the contacts after growing "
               "more than this many times within the last 10 guard checks (not judged in the "
               "first 20 checks, at most 2,000 steps: the start from rest) and, without box "
               "deformation (and not with clumps under gravity), the balls hold more energy "
               "than their initial energy plus the absolute work of the walls since the stage "
               "start: energy the integration created. The energy judged is the one the "
               "leapfrog conserves: kinetic (from the full-step velocities) + stored + "
               "gravity's potential - the step excess sum dt^2 |F|^2 / 8m (+ the same for the "
               "moments), exact for linear contacts between the steps where contacts start or "
               "end (each of those may change it by up to (w dt)^2/4 of the pair's energy: "
               "(dt / t_crit)^2 / 2 of the energy supplied is allowed for it, dt / t_crit of "
               "the stage's timestep choice), so a stable elastic impact is not judged as "
               "created energy. A specimen that collapses converts the platen's work into "
               "kinetic energy and is not stopped by this guard (use the failure stops below); "
               "0: off"},
          {.name = "guard",
           .field = &S::guard,
           .choices = {"stop", "warn"},
           .spec = "-",
           .brief = "a tripped stability check: \"stop\" (exit 3) | \"warn\" (non-finite always "
                    "stops)",
           .meaning = "what a tripped stability check does (see \"Stability guard\" below): "
                      "`stop` ends the run as unstable (exit status 3, `status = \"unstable\"`, "
                      "the message in `stop_reason`); `warn` prints one warning per check to "
                      "stderr, keeps them in summary.json `guard.warnings` and goes on. "
                      "Non-finite values always stop"},
          {.name = "max_overlap",
           .field = &S::max_overlap,
           .range = kNonNegative,
           .spec = "-",
           .brief = "guard: largest overlap / radius of the smaller ball (0: off)",
           .meaning = "stability check at every history record: the largest overlap of a "
                      "ball-ball contact over the radius of the smaller ball, or of a ball-wall "
                      "contact over the ball's radius, must not exceed this; 0: off"},
          {.name = "max_burgers_step",
           .field = &S::max_burgers_step,
           .range = kNonNegative,
           .spec = "5.4",
           .brief = "guard: largest dt K/C of a Burgers element (0: off)",
           .meaning = "stability check at the main stage start (and at each timestep "
                      "re-estimate): dt K/C of every Burgers element (Maxwell km/cm, Kelvin "
                      "kk/ck of each table in use) must not exceed this; the central-difference "
                      "update is off by about (dt K/C)^2/12 per retardation time (0.08 % at "
                      "0.1); 0: off"},
          {.name = "servo_every",
           .field = &S::servo_every,
           .unit = "steps",
           .min = 1,
           .spec = "6",
           .brief = "between servo updates",
           .meaning = "steps between servo updates of the servo-controlled walls (SPEC 6)"},
          {.name = "gauge_thickness",
           .field = &S::gauge_thickness,
           .range = kUnitAboveZero,
           .spec = "8",
           .brief = "radial gauge band height / sample height",
           .meaning = "radial gauge band height / sample height (SPEC 8; 0.8 recommended, 0.1 "
                      "gives about 4 % error)"},
          {.name = "max_strain_rate",
           .field = &S::max_strain_rate,
           .unit = "1/s",
           .range = kNonNegative,
           .brief = "failure stop on the axial strain rate (0: off)",
           .meaning = "failure stop: the main stage ends (\"failure: ...\") when the axial "
                      "strain rate over the last `failure_window` history records since the "
                      "load went on (fewer at first, so a specimen that runs away as it is "
                      "loaded stops at once) exceeds this; with servo-controlled walls the load "
                      "is on from the first history record at which every servo-controlled "
                      "wall's stress is within 5 % of its target, so the loading ramp, whose "
                      "rate the servo's speed sets, is not judged (0: off)"},
          {.name = "failure_rate_ratio",
           .field = &S::failure_rate_ratio,
           .range = kNonNegative,
           .brief = "failure stop at this x the slowest rate (0: off)",
           .meaning = "failure stop when the axial strain rate (over the last `failure_window` "
                      "records since the load went on, as for `max_strain_rate`) exceeds this "
                      "multiple of the slowest such rate so far, the onset of runaway "
                      "(tertiary) creep (0: off)"},
          {.name = "failure_window",
           .field = &S::failure_window,
           .unit = "history records",
           .min = 1,
           .brief = "span of the strain rate of the failure stops",
           .meaning = "span of the strain rate the two failure stops judge: the change of "
                      "axial strain over this many history records; a span of one record "
                      "reacts to the servo's jitter (a slowest \"rate\" from a quiet pair of "
                      "records makes any later record look like runaway creep)"},
          {.name = "deviator_stress",
           .field = &S::deviator_stress,
           .unit = "Pa",
           .range = kNonNegative,
           .brief = "triaxial creep deviator q (0: off)",
           .meaning = "triaxial creep (Eq. 7.1-7.2): deviator q; with `stress_ratio` the "
                      "confining stress is P = q (eta - 1/3), the cylinder `lateral` is "
                      "servo-controlled to P and the platen `top` to q + P (walls without their "
                      "own `servo_stress`; the preparation must keep the lateral wall); 0: off"},
          {.name = "stress_ratio",
           .field = &S::stress_ratio,
           .range = kNonNegative,
           .allowed_text = ">= 1/3 with `deviator_stress`",
           .brief = "triaxial creep stress ratio eta = Sm/q",
           .meaning = "eta = Sm / q of the triaxial creep test (1/3: uniaxial stress state); "
                      "`summary.json` `results.triaxial` reports the measured P, S33, q, Sm and "
                      "eta"},
          {.name = "backend",
           .field = &S::backend,
           .choices = {"default", "serial", "openmp", "cuda"},
           .spec = "-",
           .brief = "\"default\" | \"serial\" | \"openmp\" | \"cuda\"",
           .meaning = "Kokkos execution space to run on"},
          {.name = "precision",
           .field = &S::precision,
           .choices = {"double", "float"},
           .default_text = "unset (the build's own)",
           .spec = "-",
           .brief =
               "\"double\" | \"float\" state and forces (unset: this build's, " DEM_BUILD_PRECISION
               ")",
           .meaning =
               "floating-point type of state and forces (sums are always `double`). It is "
               "fixed when the engine is compiled (`dem info` prints it), so a `double` build "
               "runs a `float` scene in `dem-float` beside it (the CMake target `dem-float` of "
               "the same build tree, not built by default: `cmake --build build/openmp "
               "--target dem-float`), and says so on stderr; without it the run stops with "
               "that command in the message. `summary.json` `precision` records what ran. "
               "`dem sweep`/`dem tradeoff` members of the other precision run as `dem-float "
               "run` on the same scene, overrides and specimen"},
          {.name = "seed",
           .field = &S::seed,
           .spec = "7",
           .brief = "random seed (packing)",
           .meaning = "random seed (packing)"},
      }};
  return schema;
}

const TableSchema<MotionSettings>& motion_schema() {
  using S = MotionSettings;
  static const TableSchema<S> schema{
      "motion",
      "3",
      {
          {.name = "gravity",
           .field = &S::gravity,
           .unit = "m/s^2",
           .brief = "gravitational acceleration"},
          {.name = "local_damping",
           .field = &S::local_damping,
           .range = kUnitBelowOne,
           .brief = "local damping alpha (0: off)",
           .meaning = "local non-viscous damping alpha (SPEC 3; 0 disables)"},
      }};
  return schema;
}

const TableSchema<TimestepSettings>& timestep_schema() {
  using S = TimestepSettings;
  static const TableSchema<S> schema{
      "timestep",
      "4",
      {
          {.name = "safety",
           .field = &S::safety,
           .range = kUnitAboveZero,
           .brief = "dt = safety * t_crit",
           .meaning = "dt = safety * t_crit (SPEC 4)"},
          {.name = "fixed",
           .field = &S::fixed,
           .unit = "s",
           .range = kNonNegative,
           .brief = "> 0 uses this dt instead of the estimate"},
          {.name = "update_every",
           .field = &S::update_every,
           .unit = "steps",
           .min = 0,
           .brief = "between dt re-estimates (0: once per stage)",
           .meaning = "steps between re-estimates (0: estimate once per stage). The main "
                      "stage's estimate counts, besides the current contacts, the stiffest wall "
                      "a ball can reach before the next estimate: within the neighbour skin + "
                      "(ball speed + wall speed) T + |g| T^2 / 2, T = `update_every` steps, "
                      "else the whole stage (whatever `run.steps` / `run.time`, so that a run "
                      "extended with `--resume` keeps the step of the longer run done in one "
                      "go); the other stages count the walls within the neighbour skin"},
      }};
  return schema;
}

const TableSchema<NeighbourSettings>& neighbour_schema() {
  using S = NeighbourSettings;
  static const TableSchema<S> schema{
      "neighbour",
      "-",
      {
          {.name = "skin",
           .field = &S::skin,
           .range = kPositive,
           .brief = "Verlet skin as a fraction of the mean diameter",
           .meaning = "Verlet skin as a fraction of the mean ball diameter"},
      }};
  return schema;
}

const TableSchema<DomainSettings>& domain_schema() {
  using S = DomainSettings;
  static const TableSchema<S> schema{
      "domain",
      "-",
      {
          {.name = "periodic", .field = &S::periodic, .brief = "periodic x, y, z"},
          {.name = "lo",
           .field = &S::lo,
           .unit = "m",
           .brief = "box lower corner (periodic axes only)"},
          {.name = "hi",
           .field = &S::hi,
           .unit = "m",
           .allowed_text = "`hi > lo` on periodic axes",
           .brief = "box upper corner (periodic axes only)"},
          {.name = "strain_rate",
           .field = &S::strain_rate,
           .unit = "1/s",
           .allowed_text = "0 on non-periodic axes",
           .brief = "affine deformation of periodic axes",
           .meaning = "affine deformation rate of the periodic axes"},
      }};
  return schema;
}

}  // namespace dem::scene_schema
