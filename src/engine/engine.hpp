// The DEM engine: storage, the calculation cycle of SPEC section 3 and the walls. It knows
// nothing of protocols; those drive it through this interface (src/protocol/).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/backend.hpp"
#include "engine/ball_contacts.hpp"
#include "engine/ball_law.hpp"
#include "engine/comm.hpp"
#include "kernels/clump_motion.hpp"

namespace dem {

using Vec3 = std::array<double, 3>;

struct BallInput {
  std::vector<Vec3> x;           // m
  std::vector<double> r;         // m
  std::vector<Vec3> v = {};      // m/s (optional)
  std::vector<Vec3> w = {};      // rad/s (optional)
  std::vector<char> fixed = {};  // 1: the ball never moves (optional; v and w must be 0)
};

struct WallState {
  std::string name;
  WallType type = kPlaten;
  Vec3 point{0, 0, 0};         // m
  Vec3 normal{0, 0, 1};        // inward unit normal (platen)
  double radius = 0;           // m
  double height = 0;           // m (cylinder)
  Vec3 velocity{0, 0, 0};      // m/s (platen)
  double radial_velocity = 0;  // m/s (cylinder)
  WallLaw law;                 // ball-wall contact law (contact-level values)
  bool active = true;
};

struct EngineSettings {
  Backend backend = default_backend();
  double density = 2630.0;         // kg/m^3, including density scaling
  BallLaw ball_law = LinearLaw{};  // ball-ball contact law (contact-level values)
  double skin = 0;                 // m, Verlet skin
  std::array<bool, 3> periodic{false, false, false};
  Vec3 box_lo{0, 0, 0}, box_hi{0, 0, 0};  // m (periodic axes)
  Vec3 strain_rate{0, 0, 0};              // 1/s, box deformation of periodic axes
  Vec3 gravity{0, 0, 0};                  // m/s^2
  double local_damping = 0;
};

struct BondRecord {
  GlobalId gi = -1, gj = -1;  // global ball ids
  int state = 0;              // BondState
};

struct WallLoad {
  Vec3 force{0, 0, 0};  // N, total force of the balls on the wall
  double normal = 0;    // N, compressive normal load (platen: along -n; cylinder: outward)
  double stress = 0;    // Pa, normal load / area (SPEC 6)
  double area = 0;      // m^2, platen: sample cross-section; cylinder: 2 pi R H
  int contacts = 0;
  double stored_energy = 0;        // J, in the wall's contacts
  double force_magnitude_sum = 0;  // N, sum of |F| over its contacts
};

struct Measurements {
  // Energies at the time t of the last step's forces: kinetic from the full-step velocities
  // (v(t - dt/2) + v(t + dt/2))/2, stored from the overlaps U(t) (kernels/measure.hpp).
  double kinetic_energy = 0;    // J, translational + rotational
  double potential_energy = 0;  // J, -sum m g . x of the free balls (0 without gravity)
  // J, what kinetic + stored + potential exceeds the leapfrog's conserved energy by
  // (sum dt^2 |F|^2 / 8m + rotation; exact for linear contacts): the energy guard's allowance.
  double step_energy_excess = 0;
  double stored_energy = 0;       // J, elastic energy in contacts (balls and walls)
  double mean_unbalanced = 0;     // N, mean |net force| per ball
  double max_unbalanced = 0;      // N, largest |net force| of a ball or clump
  double mean_contact_force = 0;  // N, mean |contact force| (ball-ball and ball-wall)
  double unbalanced_ratio = 0;    // mean_unbalanced / mean_contact_force
  int contacts = 0;               // touching (or bonded) ball-ball contacts
  double coordination = 0;        // 2 contacts / balls
  int bonds = 0;                  // intact bonds
  int removed_bonds = 0;          // contacts whose bond was removed (in the neighbour list)
  std::int64_t broken_bonds = 0;  // bonds broken since the engine started
  std::vector<WallLoad> walls;    // same order as walls()
};

// The largest contact overlap relative to the radius of the smaller ball (ball-ball) or of
// the ball (ball-wall), and where it is: the stability guard's overlap check.
struct OverlapSite {
  double ratio = 0;
  int ball = -1;   // -1: nothing touches
  int other = -1;  // the second ball of a ball-ball contact, else -1
  int wall = -1;   // the wall of a ball-wall contact, else -1
};

// Host copy of one clump's state (Engine::clumps()).
struct ClumpState {
  Vec3 x{0, 0, 0};                      // m, centre of mass
  Vec3 v{0, 0, 0};                      // m/s
  Vec3 angular_momentum{0, 0, 0};       // kg m^2/s, world frame
  Vec3 angular_velocity{0, 0, 0};       // rad/s, world frame
  std::array<double, 4> q{1, 0, 0, 0};  // body -> world orientation (w, x, y, z)
  Vec3 principal_inertia{0, 0, 0};      // kg m^2, body axes
  double mass = 0;                      // kg
  std::vector<int> members;             // ball indices
};

// The complete mutable state of an engine (Engine::checkpoint), host copies: restored
// into an engine built from the same scene, the run continues bit for bit. Contact laws,
// wall laws and settings come from the scene, not from here.
struct EngineCheckpoint {
  std::vector<Vec3> x, v, w, x_ref;  // m, m/s, rad/s, m (position at the last build)
  std::vector<Vec3> f, m;            // N, N m: net force and moment of the last step
  std::vector<double> radius;        // m
  std::vector<std::int64_t> gid;
  std::vector<std::string> wall_names;
  std::vector<Vec3> wall_point, wall_velocity;            // m, m/s
  std::vector<double> wall_radius, wall_radial_velocity;  // m, m/s
  std::vector<int> wall_active;
  std::vector<std::vector<Vec3>> wall_shear;  // N, per wall: each ball's shear force on it
  std::vector<std::vector<Vec3>> wall_force;  // N, per wall: each ball's force on it (last step)
  ContactArrays contacts;
  std::vector<std::pair<PairKey, int>> bond_memory;  // (pair of global ids, BondState)
  std::vector<BreakEvent> breaks;
  std::vector<NamedArray> clumps;             // every ClumpViews array by name (none: no clumps)
  std::vector<double> member_mass_share;      // per ball (clumps)
  std::vector<std::int64_t> body;             // per ball: its clump, -1 free
  Vec3 box_lo{0, 0, 0}, box_length{0, 0, 0};  // m
  double time = 0, timestep = 0;              // s
  double growth_since_build = 0;              // m
  double local_damping = 0, friction = 0;
  std::int64_t step = 0, builds = 0;
  int bonds_beyond_cutoff = 0;
  bool rebuild_pending = false;  // the next step starts with a neighbour rebuild
};

class Engine {
 public:
  Engine(const EngineSettings& settings, const BallInput& balls, std::vector<WallState> walls);

  // Runs `steps` calculation cycles (SPEC 3).
  void cycle(std::int64_t steps);

  // SPEC 4 estimate. Walls count for the balls that touch them or can reach them within
  // `horizon` seconds (kernels/timestep.hpp: the neighbour skin, the ball's and the wall's
  // speed and gravity over the horizon); horizon 0: the skin only.
  CriticalStep critical_timestep(bool conservative, double horizon = 0);
  void set_timestep(double dt) { dt_ = dt; }
  double timestep() const { return dt_; }

  // Coulomb coefficient of unbonded ball-ball contacts of the current law.
  double friction() const { return friction_of(ball_law()); }
  void set_friction(double mu);
  BallLaw ball_law() const;
  // Changes the ball-ball law: bond states carry over between laws with bonds, all other
  // contact state starts fresh (see ball_contacts.hpp).
  void set_ball_law(const BallLaw& law);

  // Bonds (SPEC 5.3). Bonds every touching contact never bonded before; returns how many.
  int bond_contacts();
  // Removes round(fraction x intact bonds) bonds chosen by a seeded hash of the pairs;
  // those contacts use the law's removed-bond friction from now on. Returns how many.
  int remove_bonds(double fraction, std::uint64_t seed);
  // Bonded pairs and the remembered broken / removed ones (a prepared specimen's bonds).
  std::vector<BondRecord> bond_list() const;
  // Sets those states again on this engine's pairs (bonded ones get strengths from the
  // current law); bonded pairs must be within the neighbour cut-off.
  void restore_bonds(const std::vector<BondRecord>& bonds);
  // Every break so far, in (time, gi, gj) order.
  const std::vector<BreakEvent>& breaks() const { return breaks_; }
  void set_local_damping(double alpha) { settings_.local_damping = alpha; }
  double local_damping() const { return settings_.local_damping; }
  void set_strain_rate(const Vec3& rate) { settings_.strain_rate = rate; }

  // Multiplies every radius by `factor` (masses follow); the next step rebuilds as needed.
  void scale_radii(double factor);
  void set_radii(const std::vector<double>& r);
  // Replicates the balls of a fully periodic box nx x ny x nz times (contact history is
  // not replicated: the copies start without shear history).
  void replicate(int nx, int ny, int nz);
  void force_rebuild() { rebuild_pending_ = true; }

  std::vector<WallState>& walls() { return walls_; }
  const std::vector<WallState>& walls() const { return walls_; }
  int wall_index(const std::string& name) const;  // -1 when absent
  void remove_wall(const std::string& name);      // the wall stops acting from the next step
  // m, distance between the walls named "top" and "bottom" along the bottom normal (0 when
  // either is missing): the specimen height of SPEC 8.
  double platen_gap() const;
  // m, the same distance signed: negative once the top platen has passed the bottom one.
  double platen_separation() const;
  double max_radius() const { return max_radius_; }  // m, largest ball radius

  Measurements measure();
  OverlapSite largest_overlap();
  // Free balls whose centre is more than their radius behind active platen `wall` (passed
  // through it: the plane's side the normal points away from), the guard's fall-through check.
  int balls_behind_platen(int wall);
  // Loads of the walls alone (cheaper than measure(); the servo's input).
  std::vector<WallLoad> wall_loads();

  int ball_count() const { return particles_.n; }
  std::int64_t step_count() const { return step_; }
  double time() const { return time_; }
  std::int64_t neighbour_builds() const { return builds_; }
  // Bonded pairs kept in the neighbour list beyond its cut-off at the last build.
  int bonds_beyond_cutoff() const { return bonds_beyond_cutoff_; }
  int pair_count() const;
  // Bytes held by the ball-ball contacts (pairs, results, history, break log).
  std::size_t contact_bytes() const;
  Backend backend() const { return settings_.backend; }
  Vec3 box_lo() const;
  Vec3 box_length() const;

  // Puts the balls in a new local order: ball k of the result is the ball at local index
  // order[k] now (order is a permutation of 0..n-1). Global ids go with their balls, and so
  // does every contact's history (matched by global ids at the neighbour rebuild this does,
  // kernels/contact_set.hpp). The order of the per-ball sums changes, so later results
  // agree with an engine not reordered to rounding, not bit for bit.
  void reorder_balls(const std::vector<int>& order);
  // Global id of each ball, in local order; one ball's (-1 for no ball), and the local index
  // of an id (-1 where this process holds no such ball).
  std::vector<GlobalId> global_ids() const;
  GlobalId global_id(int ball) const;
  int local_index(GlobalId id) const;
  // The processes this engine's reductions combine over (engine/comm.hpp): serial, one.
  const Comm& comm() const { return *comm_; }

  // Host copies for output and tests, in local order.
  std::vector<Vec3> positions() const;
  std::vector<Vec3> velocities() const;
  std::vector<Vec3> angular_velocities() const;
  std::vector<double> radii() const;
  std::vector<double> masses() const;
  void set_velocities(const std::vector<Vec3>& v);
  void set_angular_velocities(const std::vector<Vec3>& w);
  void set_positions(const std::vector<Vec3>& x);
  // Touching or bonded ball-ball contacts: (i, j), force on j, stored shear force on j.
  using ContactRecord = dem::ContactRecord;
  std::vector<ContactRecord> contacts() const;
  // Contacts per ball: engaged ball-ball contacts plus touching walls (SPEC 7, step 6).
  std::vector<int> contact_counts() const;
  // The same from contacts() already fetched (saves a second host copy).
  std::vector<int> contact_counts(const std::vector<ContactRecord>& ball_contacts) const;

  const ParticleViews& particles() const { return particles_; }

  // Clumps (SPEC 2, src/engine/engine_clumps.cpp). Each group of ball indices becomes one
  // rigid body at the members' current places: mass and inertia of the union of the
  // members (overlaps counted once, src/clump/clump_template.hpp) at the engine's density,
  // principal axes as body axes, velocity the members' mean, no spin. Members of one clump
  // never get a contact between them. A ball can be in one clump only. Radii of members
  // cannot change afterwards (scale_radii / set_radii refuse).
  void make_clumps(const std::vector<std::vector<int>>& groups);
  int clump_count() const { return clumps_.n; }
  int member_count() const { return clumps_.n ? static_cast<int>(clumps_.member.extent(0)) : 0; }
  std::vector<ClumpState> clumps() const;
  // Clump of every ball (-1: a free ball).
  std::vector<int> clump_ids() const;
  // Sets the world angular velocity of clump k (its angular momentum follows).
  void set_clump_spin(int k, const Vec3& omega);

  // Checkpoints (src/engine/engine_checkpoint.cpp). restore() needs an engine built from
  // the same scene (ball count, wall names, contact law), clumps or not.
  EngineCheckpoint checkpoint() const;
  void restore(const EngineCheckpoint& state);

 private:
  template <class Exec>
  void cycle_impl(const Exec& exec, std::int64_t steps);
  // The neighbour list and contact set for the balls as they are; with `keep_results` the
  // last step's pair forces are carried (a rebuild between steps: reorder_balls).
  template <class Exec>
  void rebuild(const Exec& exec, bool keep_results = false);
  void rebuild_between_steps();
  // The box after this step's affine deformation; fills mp.remap.
  Box deformed_box(MotionParams& mp) const;
  void update_masses();
  WallSet device_walls() const;
  WallLaws<WallLaw> wall_laws() const;
  Box box() const { return box_; }
  void drain_breaks();
  void remember_bonds(const std::vector<PairKey>& keys, int state);

  template <class V>
  struct RuntimeOf;
  template <class... L>
  struct RuntimeOf<std::variant<L...>> {
    using type = std::variant<BallContacts<L>...>;
  };
  using BallRuntime = RuntimeOf<BallLaw>::type;
  static BallRuntime make_runtime(const BallLaw& law, Backend backend);

  void apply_member_masses();

  EngineSettings settings_;
  std::shared_ptr<const Comm> comm_ = std::make_shared<SerialComm>();
  ParticleViews particles_;
  ClumpViews clumps_;
  bool has_fixed_ = false;                 // some ball never moves (body kFixedBody)
  std::vector<double> member_mass_share_;  // per ball: its share of its clump's mass (0: free)
  BallRuntime contacts_;
  std::vector<BreakEvent> breaks_;
  // Broken or removed pairs (sorted keys, kernels/contact/bond.hpp), host and device copies.
  std::vector<std::pair<PairKey, int>> memory_host_;
  BondMemory memory_;
  WallContactState<WallLaw> wall_state_;
  std::vector<WallState> walls_;
  Box box_;
  double dt_ = 0;
  double time_ = 0;
  std::int64_t step_ = 0;
  std::int64_t builds_ = 0;
  int bonds_beyond_cutoff_ = 0;
  bool rebuild_pending_ = true;
  double growth_since_build_ = 0;  // m, largest radius increase since the last build
  double max_radius_ = 0;
};

}  // namespace dem
