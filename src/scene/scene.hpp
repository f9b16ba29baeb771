// Scene: the validated, fully resolved description of one run (SPEC sections 2-6).
// Every field has its SI unit in the comment; the defaults here are the scene's defaults.
// Each key's unit, range and meaning are declared with its field in the scene schema
// (scene_schema.hpp), from which the loader, `dem show` and docs/scene-reference.md come.
// Produced by load_scene() from a TOML file; consumed by the engine and the protocols.
// Host-only.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace dem {

using Vec3d = std::array<double, 3>;

struct RunSettings {
  std::string name = "run";
  // Main-stage protocol (src/protocol/protocol_registry.cpp): "compress" (walls and box move
  // as prescribed or servo-controlled) or "cycle" (every boundary held where it is).
  std::string protocol = "compress";
  std::int64_t steps = 0;            // steps of the main stage (0: use time)
  double time = 0.0;                 // s, simulated time of the main stage (0: use steps)
  double max_axial_strain = 0.0;     // stop when |platen strain| reaches this (0: off)
  std::int64_t history_every = 100;  // steps between history records
  std::int64_t servo_every = 1;      // steps between servo updates (SPEC 6)
  double gauge_thickness = 0.8;      // radial gauge band height / sample height (SPEC 8)
  double max_strain_rate = 0.0;      // 1/s, failure stop on |axial strain rate| (0: off)
  double failure_rate_ratio = 0.0;   // failure stop at this x the slowest rate so far (0: off)
  std::int64_t failure_window = 10;  // history records the failure strain rate is taken over
  // Triaxial creep (SPEC 8, Eq. 7.1-7.2): deviator q and stress ratio eta = Sm/q give the
  // confining stress P = q (eta - 1/3); the top platen is servo-controlled to q + P and the
  // cylinder "lateral" to P. 0: off.
  double deviator_stress = 0.0;     // Pa, q
  double stress_ratio = 0.0;        // -, eta
  std::string backend = "default";  // "default" | "serial" | "openmp" | "cuda"
  std::uint64_t seed = 1;           // random seed (packing)
  std::int64_t snapshot_every = 0;  // steps between ParaView snapshots (0: none)
  double max_kinetic_growth = 100;  // stability guard (protocol/energy_guard.hpp; 0: off)
  // Stability guard (protocol/stability_guard.hpp): what a tripped check does ("stop": the
  // run ends as unstable, exit 3; "warn": one warning per check, kept in summary.json).
  // Non-finite values always stop.
  std::string guard = "stop";
  double max_overlap = 0.25;      // largest contact overlap / radius of the smaller ball (0: off)
  double max_burgers_step = 0.1;  // largest dt K/C of a Burgers element (0: off)
  // "double" | "float": the type of state and forces; a build runs a scene of the other one
  // in its sibling executable (run/precision.hpp). Empty: the build's own.
  std::string precision;
  // Stop at the first history record where the sample's |E| (SPEC 8, Eq. 5.18) reaches this
  // (0: off); needs the sample gauges (two platens, gauge balls).
  double max_distortional_strain = 0.0;
};

struct MaterialSettings {
  double radius = 0.94e-3;     // m, ball radius (mean when radius_spread > 0)
  double radius_spread = 0.0;  // relative half-width of a uniform radius distribution
  double density = 2630.0;     // kg/m^3, grain density before scaling
  double density_scale = 1.0;  // SPEC 4: mass multiplier (dt grows with sqrt)
  double kn = 1.0e7;  // N/m, ball normal (compressive, Kc) stiffness (series) or contact value
  std::optional<double>
      kt;             // N/m, tensile normal stiffness Kt of bonded contacts (SPEC 5.2); unset: kn
  double ks = 1.0e7;  // N/m, ball shear stiffness (series) or contact value
  double friction = 0.5;  // Coulomb coefficient at ball-ball contacts
  // contact.model = "hertz-mindlin" only (docs/contact-hertz-mindlin.md); kn, ks, kt unused.
  double youngs_modulus = 0.0;  // Pa, E of the balls (required, > 0)
  double poisson_ratio = 0.25;  // -, nu in [0, 0.5)
  double restitution = 1.0;     // -, e in (0, 1] of ball-ball and ball-wall impacts (1: no damping)
};

// One Burgers parameter set (SPEC 5.4; the study's K0, C_inf, K1, C1), contact-level values.
struct BurgersSet {
  double km = 0;  // N/m, Maxwell spring K0
  double cm = 0;  // N s/m, Maxwell dashpot C_inf
  double kk = 0;  // N/m, Kelvin spring K1
  double ck = 0;  // N s/m, Kelvin dashpot C1
  bool given = false;
};

struct BurgersSettings {
  BurgersSet compression;            // model "burgers"
  BurgersSet tension;                // both models
  BurgersSet shear;                  // both models
  double compression_stiffness = 0;  // N/m, Ec of model "burgers-modified"
};

struct FilmSettings {
  bool enabled = false;            // SPEC 5.5, scales the tensile Burgers set
  double half_thickness = 5.0e-5;  // m, T0 (film thickness 2 T0 = 0.1 mm)
  double aspect_ratio = 10.0;      // A_init
  double a0 = 3.1;                 // A0 of T_TF(A) = (A/A0)^((n+1)/n) + 1
  double creep_exponent = 1.0;     // n
};

struct ContactSettings {
  // "linear" (SPEC 5.1-5.2), "burgers", "burgers-modified" (5.4), "hertz-mindlin"
  // (docs/contact-hertz-mindlin.md)
  std::string model = "linear";
  std::string stiffness = "series";  // "series": K = kA kB/(kA+kB); "contact": given values
  double normal_damping = 0.0;       // viscous dashpot, fraction of critical (0 = none)
  double shear_damping = 0.0;        // viscous dashpot, fraction of critical (0 = none)
  BurgersSettings burgers;
  FilmSettings film;
};

// Contact bonds (SPEC 5.3), made at the start of the main stage.
struct BondSettings {
  bool enabled = false;
  double normal_strength = 0;        // N, phi_n (mean); or from grain_normal_strength
  double shear_strength = 0;         // N, phi_s (mean); or from grain_shear_strength
  double grain_normal_strength = 0;  // Pa, sigma_c: phi_n = 4 sigma_c R^2
  double grain_shear_strength = 0;   // Pa, tau_c: phi_s = 4 tau_c R^2
  double normal_strength_sd = 0;     // N, standard deviation of phi_n (0: fixed)
  double shear_strength_sd = 0;      // N, standard deviation of phi_s (0: fixed)
  std::uint64_t seed = 1;            // strength draws and bond removal
  bool bond_new_contacts = false;    // contacts that form later bond too
  double remove_fraction = 0;        // fraction of the bonds removed before loading
  std::optional<double>
      removed_friction;  // Coulomb coefficient of removed-bond contacts; unset: material.friction
  // Shear at a Burgers contact without an intact bond (removed, broken, never bonded):
  // "burgers" keeps the shear Burgers element with the Coulomb cap; "frictional" (SPEC 11:
  // "represented by frictional behaviour") a linear spring material.ks with the cap.
  std::string unbonded_shear = "burgers";
};

struct MotionSettings {
  Vec3d gravity{0.0, 0.0, 0.0};  // m/s^2
  double local_damping = 0.7;    // SPEC 3 alpha (0 disables)
};

struct TimestepSettings {
  double safety = 0.8;            // dt = safety * t_crit (SPEC 4)
  double fixed = 0.0;             // s; > 0 uses this dt instead of the estimate
  std::int64_t update_every = 0;  // steps between re-estimates (0: estimate once per stage)
};

struct NeighbourSettings {
  double skin = 0.1;  // Verlet skin as a fraction of the mean ball diameter
};

struct DomainSettings {
  std::array<bool, 3> periodic{false, false, false};
  Vec3d lo{0.0, 0.0, 0.0};           // m, box lower corner (periodic axes only)
  Vec3d hi{0.0, 0.0, 0.0};           // m, box upper corner (periodic axes only)
  Vec3d strain_rate{0.0, 0.0, 0.0};  // 1/s, affine deformation of periodic axes
};

struct PackSettings {
  std::string region = "cylinder";  // "cylinder" (between the platens) or "box" (domain)
  double porosity = 0.36;           // target porosity n: N = 3V(1-n)/(4 pi R^3) (SPEC 7, Eq. 4.1)
  std::int64_t count = 0;           // > 0 overrides the porosity-derived count
  double height = 29.2e-3;          // m, cylinder region height (H:D = 2:1 by default)
  double diameter = 14.6e-3;        // m, cylinder region diameter
  double initial_radius_fraction = 0.5;  // place at this fraction of the radius (SPEC 7.3)
  std::int64_t grow_steps = 2000;        // steps to expand the radii to full size
  std::int64_t settle_steps = 2000;      // frictionless settling steps after expansion
  double local_damping = 0.7;            // SPEC 3 alpha while growing and settling
  std::array<int, 3> tile{1, 1, 1};      // replicate a periodic box pack nx x ny x nz times
  // Specimen size factor: loading multiplies every length of the specimen geometry (pack
  // region, wall points, radii and heights, periodic box, pack.count by its cube) by it and
  // then sets it to 1, so a loaded (and a shown) scene always holds the scaled lengths.
  double scale = 1.0;
  // Ball file (docs/ball-files.md): the balls are read from it instead of packed. Held as
  // the absolute path (given relative to the scene file); empty: pack as above.
  std::string file;
};

// One ball a user places (a [[ball]] table or a row of a ball file, docs/ball-files.md).
// Its mass comes from material.density x material.density_scale, as for packed balls.
struct BallSettings {
  Vec3d position{0.0, 0.0, 0.0};  // m
  double radius = 0.0;            // m
  Vec3d velocity{0.0, 0.0, 0.0};  // m/s
  Vec3d spin{0.0, 0.0, 0.0};      // rad/s, angular velocity
  bool fixed = false;             // never moves (its velocity and spin must be 0)
};

// Specimen preparation after packing (SPEC 7, steps 4-8), run when enabled.
struct PrepareSettings {
  bool enabled = false;
  double target_stress = 100.0;       // Pa, isotropic wall stress to reduce the radii to (step 5)
  double equilibrium_ratio = 1.0e-3;  // unbalanced / mean contact force that counts as equilibrium
  std::int64_t check_every = 200;     // steps between equilibrium checks
  std::int64_t max_settle_steps = 200000;  // steps allowed for one equilibration
  int max_reductions = 60;                 // radius-reduction rounds allowed (step 5)
  int min_contacts = 4;                    // step 6: every ball ends with at least this many
  double enlarge_factor = 1.01;            // step 6: radius factor of a ball with too few contacts
  int max_enlarge_rounds = 400;            // step 6: rounds allowed
  double max_loose_fraction = 0;           // step 6: balls that may stay short after the rounds
  std::string finish = "remove-lateral";   // step 8: "remove-lateral" | "isotropic-servo" | "none"
  std::string lateral_wall = "lateral";    // the wall deleted by "remove-lateral"
  double confining_stress = 0.0;           // Pa, step 8 "isotropic-servo": every wall's target
};

struct WallSettings {
  std::string name;                  // unique, e.g. "top", "bottom", "lateral"
  std::string type = "platen";       // "platen" (finite disc) or "cylinder" (inward facing)
  Vec3d point{0.0, 0.0, 0.0};        // m, platen centre / a point on the cylinder axis
  Vec3d normal{0.0, 0.0, 1.0};       // platen normal, pointing into the sample
  double radius = 0.0;               // m, platen disc radius / cylinder radius
  double height = 0.0;               // m, cylinder length along z from point (0: unbounded)
  double kn = 2.0e8;                 // N/m, wall normal stiffness
  double ks = 0.0;                   // N/m, wall shear stiffness
  double friction = 0.0;             // Coulomb coefficient at ball-wall contacts
  Vec3d velocity{0.0, 0.0, 0.0};     // m/s, platen translation velocity
  double radial_velocity = 0.0;      // m/s, cylinder radius rate (positive = opening)
  std::int64_t remove_at_step = -1;  // delete the wall at this step of the main stage (-1: never)
  // Servo control (SPEC 6) in the main stage: the wall moves so that its stress reaches
  // servo_stress; unset: the wall follows velocity / radial_velocity.
  std::optional<double> servo_stress;  // Pa, compressive target
  double servo_relaxation = 0.5;       // alpha of G = alpha A / (kn Nc dt), (0, 1]
  double servo_max_speed = 0.5;        // m/s, cap on |v|
  // contact.model = "hertz-mindlin": the wall's material (kn, ks unused); unset: the balls'.
  std::optional<double> youngs_modulus;  // Pa
  std::optional<double> poisson_ratio;   // -
};

// Protocol C1 (SPEC 9): the prepared spheres become two-ball clumps, which are compacted
// axially with the lateral wall fixed, released and trimmed to H:D = 2:1 before bonding.
struct ClumpSettings {
  bool enabled = false;
  double size_ratio = 2.0 / 3.0;          // small / large member diameter
  double volume_factor = 1.0;             // clump volume / volume of the sphere it replaces
  std::uint64_t seed = 1;                 // random orientations
  double compaction_stress = 2.0e7;       // Pa, top platen servo, lateral wall fixed
  double release_stress = 1.0e3;          // Pa, where the platen is released to
  int release_stages = 10;                // geometric steps from compaction to release stress
  std::int64_t max_stage_steps = 100000;  // steps allowed per servo stage
  double height_to_diameter = 2.0;        // trim target H:D (0: no trimming)
  std::string top_wall = "top";           // the servo-controlled platen
};

struct Scene {
  std::string source;  // file path or "<embedded default>"
  RunSettings run;
  MaterialSettings material;
  ContactSettings contact;
  BondSettings bonds;
  MotionSettings motion;
  TimestepSettings timestep;
  NeighbourSettings neighbour;
  DomainSettings domain;
  PackSettings pack;
  PrepareSettings prepare;
  ClumpSettings clumps;
  std::vector<WallSettings> walls;
  // Placed balls: the [[ball]] tables, or the rows of pack.file. Non-empty: no packing.
  std::vector<BallSettings> balls;
};

}  // namespace dem
