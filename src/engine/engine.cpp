#include "engine/engine.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <algorithm>

#include "engine/host_views.hpp"
#include "engine/spatial_order.hpp"
#include "kernels/binning.hpp"
#include "kernels/measure.hpp"

namespace dem {

// The engine's own kernels as function templates of the execution space: a device lambda may
// not be defined inside the generic lambdas that with_backend() calls, nor in a private member.
namespace engine_kernels {

// Solid-sphere masses and moments of inertia from the radii; returns the largest radius.
template <class Exec>
double update_masses(const Exec& exec, const ParticleViews& p, double density) {
  Kokkos::parallel_for(
      "update_masses", Kokkos::RangePolicy<Exec>(exec, 0, p.n), KOKKOS_LAMBDA(const int i) {
        const Real r = p.radius(i);
        p.mass(i) = static_cast<Real>(density * 4.0 / 3.0 * std::numbers::pi * r * r * r);
        p.inertia(i) = Real(0.4) * p.mass(i) * r * r;
      });
  return parallel_max(
      exec, p.n, KOKKOS_LAMBDA(int i) { return p.radius(i); });
}

// The largest coordinate `a` of the first n balls (of their negatives when `negate`).
template <class Exec>
double max_coordinate(const Exec& exec, const Vec3View& x, int n, int a, bool negate) {
  return parallel_max(
      exec, n, KOKKOS_LAMBDA(int i) { return negate ? -x(i, a) : x(i, a); });
}

template <class Exec>
void scale_radii(const Exec& exec, const RealView& r, int n, double factor) {
  Kokkos::parallel_for(
      "scale_radii", Kokkos::RangePolicy<Exec>(exec, 0, n),
      KOKKOS_LAMBDA(const int i) { r(i) *= static_cast<Real>(factor); });
  exec.fence();
}

// Balls with x . n - c < -r: behind the plane through c with unit normal n by more than r.
template <class Exec>
int count_behind(const Exec& exec, const ParticleViews& p, Vec3 c, Vec3 n) {
  int count = 0;
  const Real c0 = c[0], c1 = c[1], c2 = c[2], n0 = n[0], n1 = n[1], n2 = n[2];
  Kokkos::parallel_reduce(
      "balls_behind_platen", Kokkos::RangePolicy<Exec>(exec, 0, p.n),
      KOKKOS_LAMBDA(const int b, int& acc) {
        const Real d = (p.x(b, 0) - c0) * n0 + (p.x(b, 1) - c1) * n1 + (p.x(b, 2) - c2) * n2;
        if (d < -p.radius(b)) ++acc;
      },
      count);
  exec.fence();
  return count;
}

}  // namespace engine_kernels

using engine_detail::from_vec3;
using engine_detail::host_copy;
using engine_detail::to_vec3;

Engine::BallRuntime Engine::make_runtime(const BallLaw& law, Backend backend) {
  return std::visit(
      [&](const auto& l) -> BallRuntime {
        return BallContacts<std::decay_t<decltype(l)>>(l, backend);
      },
      law);
}

Engine::Engine(const EngineSettings& settings, const BallInput& balls, std::vector<WallState> walls)
    : settings_(settings),
      contacts_(make_runtime(settings.ball_law, settings.backend)),
      walls_(std::move(walls)) {
  if (walls_.size() > static_cast<std::size_t>(kMaxWalls))
    throw std::invalid_argument("at most " + std::to_string(kMaxWalls) + " walls are supported");
  if (balls.x.size() != balls.r.size())
    throw std::invalid_argument("ball positions and radii differ in count");
  if (settings_.skin <= 0) throw std::invalid_argument("neighbour skin must be > 0");
  const int n = static_cast<int>(balls.x.size());
  for (int a = 0; a < 3; ++a) {
    box_.periodic[a] = settings_.periodic[a] ? 1 : 0;
    box_.lo[a] = settings_.box_lo[a];
    box_.len[a] = settings_.box_hi[a] - settings_.box_lo[a];
    if (box_.periodic[a] && !(box_.len[a] > 0))
      throw std::invalid_argument("periodic axis " + std::to_string(a) + " needs hi > lo");
  }
  particles_.allocate(n);  // global ids 0..n-1 in input order
  auto rad = Kokkos::create_mirror_view(particles_.radius);
  for (int i = 0; i < n; ++i) rad(i) = balls.r[i];
  Kokkos::deep_copy(particles_.radius, rad);
  std::vector<Vec3> x = balls.x;
  for (auto& p : x)
    for (int a = 0; a < 3; ++a) p[a] = box_.wrap_far(a, p[a]);
  from_vec3(particles_.x, x);
  if (!balls.v.empty()) from_vec3(particles_.v, balls.v);
  if (!balls.w.empty()) from_vec3(particles_.w, balls.w);
  if (!balls.fixed.empty()) {
    if (balls.fixed.size() != balls.x.size())
      throw std::invalid_argument("ball positions and fixed flags differ in count");
    auto body = Kokkos::create_mirror_view(particles_.body);
    Kokkos::deep_copy(body, particles_.body);
    for (int i = 0; i < n; ++i)
      if (balls.fixed[i]) body(i) = kFixedBody;
    Kokkos::deep_copy(particles_.body, body);
    has_fixed_ = std::find(balls.fixed.begin(), balls.fixed.end(), 1) != balls.fixed.end();
  }
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    wall_state_.history[w] = WallLaw::allocate(n);
    wall_state_.force[w] = Vec3View("wall_force", n);
  }
  update_masses();
}

void Engine::update_masses() {
  const double density = settings_.density;
  auto p = particles_;
  with_backend(settings_.backend,
               [&](auto exec) { max_radius_ = engine_kernels::update_masses(exec, p, density); });
  double largest[] = {max_radius_};
  comm_->max(largest);
  max_radius_ = largest[0];
  if (clumps_.n > 0) apply_member_masses();
}

WallSet Engine::device_walls() const {
  WallSet ws;
  ws.count = static_cast<int>(walls_.size());
  for (int w = 0; w < ws.count; ++w) {
    const WallState& s = walls_[w];
    WallParams& d = ws.wall[w];
    d.type = s.type;
    d.active = s.active ? 1 : 0;
    for (int a = 0; a < 3; ++a) {
      d.p[a] = s.point[a];
      d.n[a] = s.normal[a];
      d.vel[a] = s.velocity[a];
    }
    d.radius = s.radius;
    d.height = s.height;
    d.radial_vel = s.radial_velocity;
  }
  return ws;
}

WallLaws<WallLaw> Engine::wall_laws() const {
  WallLaws<WallLaw> laws;
  for (std::size_t w = 0; w < walls_.size(); ++w) laws.l[w] = walls_[w].law;
  return laws;
}

int Engine::wall_index(const std::string& name) const {
  for (std::size_t w = 0; w < walls_.size(); ++w)
    if (walls_[w].name == name) return static_cast<int>(w);
  return -1;
}

void Engine::remove_wall(const std::string& name) {
  const int w = wall_index(name);
  if (w < 0) throw std::invalid_argument("no wall named '" + name + "'");
  walls_[w].active = false;
}

double Engine::platen_gap() const { return std::abs(platen_separation()); }

double Engine::platen_separation() const {
  const int t = wall_index("top"), b = wall_index("bottom");
  if (t < 0 || b < 0) return 0.0;
  double d = 0;
  for (int a = 0; a < 3; ++a) d += (walls_[t].point[a] - walls_[b].point[a]) * walls_[b].normal[a];
  return d;
}

Vec3 Engine::box_lo() const { return {box_.lo[0], box_.lo[1], box_.lo[2]}; }
Vec3 Engine::box_length() const { return {box_.len[0], box_.len[1], box_.len[2]}; }

template <class Exec>
void Engine::rebuild(const Exec& exec, bool keep_results) {
  const int n = particles_.stored();  // the grid and the reverse index hold the ghosts too
  const Real skin = settings_.skin;
  const double cut = 2.0 * max_radius_ + skin;
  CellGrid grid;
  auto x = particles_.x;
  for (int a = 0; a < 3; ++a) {
    grid.periodic[a] = box_.periodic[a];
    if (box_.periodic[a]) {
      if (box_.len[a] < 2.0 * cut)
        throw std::runtime_error("periodic box length " + std::to_string(box_.len[a]) +
                                 " m on axis " + std::to_string(a) +
                                 " is below twice the neighbour cut-off " + std::to_string(cut) +
                                 " m");
      grid.lo[a] = box_.lo[a];
      grid.n[a] = std::max(1, static_cast<int>(std::floor(box_.len[a] / cut)));
      grid.cell[a] = box_.len[a] / grid.n[a];
    } else {
      const double hi = n ? engine_kernels::max_coordinate(exec, x, n, a, false) : 0;
      const double lo = n ? -engine_kernels::max_coordinate(exec, x, n, a, true) : 0;
      grid.lo[a] = lo;
      grid.cell[a] = cut;
      grid.n[a] = std::max(1, static_cast<int>(std::floor((hi - lo) / cut)) + 1);
    }
  }
  // A few far-flung balls must not blow the grid up: coarsen (cells only get bigger).
  while (static_cast<double>(grid.n[0]) * grid.n[1] * grid.n[2] > 8.0 * n + 4096) {
    for (int a = 0; a < 3; ++a) {
      if (grid.n[a] <= 1) continue;
      grid.n[a] = (grid.n[a] + 1) / 2;
      grid.cell[a] = box_.periodic[a] ? box_.len[a] / grid.n[a] : grid.cell[a] * 2;
    }
  }
  const Bins bins = bin_particles(exec, particles_, grid);
  PairList pairs = build_pair_list(exec, particles_, box_, grid, bins, skin);
  ReverseIndex reverse = build_reverse_index(exec, n, pairs);
  drain_breaks();
  bonds_beyond_cutoff_ = std::visit(
      [&](auto& c) { return c.adopt(pairs, reverse, particles_, memory_, keep_results); },
      contacts_);
  Kokkos::deep_copy(exec, particles_.x_ref, particles_.x);
  exec.fence();
  growth_since_build_ = 0;
  ++builds_;
  rebuild_pending_ = false;
}

GlobalId Engine::global_id(int ball) const {
  if (ball < 0 || ball >= particles_.n) return -1;
  auto one = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(),
                                                 Kokkos::subview(particles_.gid, ball));
  return one();
}

int Engine::local_index(GlobalId id) const {
  if (id < 0 || id >= static_cast<GlobalId>(particles_.local_of.extent(0))) return -1;
  auto one = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(),
                                                 Kokkos::subview(particles_.local_of, id));
  return one();
}

void Engine::rebuild_between_steps() {
  with_backend(settings_.backend, [&](auto exec) { rebuild(exec, true); });
}

Box Engine::deformed_box(MotionParams& mp) const {
  Box next = box_;
  for (int a = 0; a < 3; ++a) {
    mp.remap[a] = 1;
    if (!box_.periodic[a] || settings_.strain_rate[a] == 0) continue;
    next.len[a] = box_.len[a] * (1.0 + settings_.strain_rate[a] * dt_);
    mp.remap[a] = static_cast<Real>(next.len[a] / box_.len[a]);
  }
  return next;
}

template <class Exec>
void Engine::cycle_impl(const Exec& exec, std::int64_t steps) {
  if (!(dt_ > 0)) throw std::logic_error("Engine::cycle: the timestep is not set");
  MotionParams mp;
  mp.dt = dt_;
  mp.alpha = settings_.local_damping;
  for (int a = 0; a < 3; ++a) mp.gravity[a] = settings_.gravity[a];
  const WallLaws<WallLaw> laws = wall_laws();
  ClumpMotion clump_mp;
  clump_mp.dt = mp.dt;
  clump_mp.alpha = mp.alpha;
  for (int a = 0; a < 3; ++a) clump_mp.gravity[a] = mp.gravity[a];
  const Real half_skin = 0.5 * settings_.skin;
  for (std::int64_t s = 0; s < steps; ++s) {
    if (rebuild_pending_) rebuild(exec);
    PairData pd;
    std::visit(
        [&](auto& c) {
          c.compute_forces(particles_, box_, dt_, time_);
          pd = {c.set().pairs, c.set().reverse, c.set().results};
        },
        contacts_);
    const WallSet ws = device_walls();
    const Box next = deformed_box(mp);
    mp.store_forces = s + 1 == steps;  // read only between cycle calls (measurements)
    double d2 = integrate(exec, particles_, pd, ws, laws, wall_state_, next, mp,
                          clumps_.n > 0 || has_fixed_);
    if (clumps_.n > 0) d2 = std::max(d2, move_clumps(exec, clumps_, particles_, next, clump_mp));
    box_ = next;
    for (WallState& w : walls_) {
      if (!w.active) continue;
      for (int a = 0; a < 3; ++a) w.point[a] += w.velocity[a] * dt_;
      w.radius += w.radial_velocity * dt_;
      if (w.type == kCylinder && w.radius <= 0)
        throw std::runtime_error("cylinder wall '" + w.name + "' closed to zero radius");
    }
    if (std::sqrt(d2) + growth_since_build_ > half_skin) rebuild_pending_ = true;
    ++step_;
    time_ += dt_;
  }
  exec.fence();
}

void Engine::cycle(std::int64_t steps) {
  with_backend(settings_.backend, [&](auto exec) { cycle_impl(exec, steps); });
  drain_breaks();
}

void Engine::drain_breaks() {
  std::vector<BreakEvent> fresh = std::visit([](auto& c) { return c.drain_breaks(); }, contacts_);
  if (fresh.empty()) return;
  std::vector<PairKey> keys;
  for (const BreakEvent& e : fresh) keys.push_back(pair_key(e.gi, e.gj));
  breaks_.insert(breaks_.end(), fresh.begin(), fresh.end());
  remember_bonds(keys, kBroken);
}

void Engine::remember_bonds(const std::vector<PairKey>& keys, int state) {
  for (const PairKey& k : keys) memory_host_.emplace_back(k, state);
  std::sort(memory_host_.begin(), memory_host_.end());
  const int m = static_cast<int>(memory_host_.size());
  memory_.keys = Kokkos::View<PairKey*, MemSpace>("bond_memory_keys", m);
  memory_.state = IntView("bond_memory_state", m);
  auto hk = Kokkos::create_mirror_view(memory_.keys);
  auto hs = Kokkos::create_mirror_view(memory_.state);
  for (int q = 0; q < m; ++q) hk(q) = memory_host_[q].first, hs(q) = memory_host_[q].second;
  Kokkos::deep_copy(memory_.keys, hk);
  Kokkos::deep_copy(memory_.state, hs);
  memory_.count = m;
}

void Engine::set_friction(double mu) {
  std::visit([mu](auto& c) { c.law().mu = static_cast<Real>(mu); }, contacts_);
  set_friction_of(settings_.ball_law, mu);
}

BallLaw Engine::ball_law() const {
  return std::visit([](const auto& c) -> BallLaw { return c.law(); }, contacts_);
}

void Engine::set_ball_law(const BallLaw& law) {
  with_backend(settings_.backend, [&](auto exec) {
    if (rebuild_pending_) rebuild(exec);
  });
  drain_breaks();
  const ContactCarry carried = std::visit([](const auto& c) { return c.carry(); }, contacts_);
  BallRuntime next = make_runtime(law, settings_.backend);
  std::visit([&](auto& c) { c.adopt_from(carried, particles_, memory_); }, next);
  contacts_ = std::move(next);
  settings_.ball_law = law;
}

int Engine::bond_contacts() {
  if (!has_bonds(ball_law()))
    throw std::invalid_argument("bonding needs a contact model with bonds ([bonds] enabled)");
  with_backend(settings_.backend, [&](auto exec) {
    if (rebuild_pending_) rebuild(exec);
  });
  return std::visit([&](auto& c) { return c.bond_touching(particles_, box_); }, contacts_);
}

int Engine::remove_bonds(double fraction, std::uint64_t seed) {
  if (!(fraction >= 0 && fraction <= 1))
    throw std::invalid_argument("bond removal fraction must be in [0, 1], got " +
                                std::to_string(fraction));
  if (!has_bonds(ball_law()))
    throw std::invalid_argument("bond removal needs a contact model with bonds");
  std::vector<std::tuple<double, PairKey, int>> bonded;  // (draw, key, pair index)
  const auto records = std::visit([&](const auto& c) { return c.records(particles_); }, contacts_);
  // records() lists engaged contacts, bonded ones always among them.
  for (const ContactRecord& r : records)
    if (r.bond == kBonded)
      bonded.emplace_back(pair_uniform(seed, r.gi, r.gj, 3), pair_key(r.gi, r.gj), r.pair);
  const std::size_t m =
      static_cast<std::size_t>(std::llround(fraction * static_cast<double>(bonded.size())));
  std::sort(bonded.begin(), bonded.end());
  std::vector<int> chosen;
  std::vector<PairKey> keys;
  for (std::size_t q = 0; q < m; ++q) {
    chosen.push_back(std::get<2>(bonded[q]));
    keys.push_back(std::get<1>(bonded[q]));
  }
  std::visit([&](auto& c) { c.set_bond_state(chosen, kRemoved, particles_); }, contacts_);
  remember_bonds(keys, kRemoved);
  return static_cast<int>(m);
}

std::vector<BondRecord> Engine::bond_list() const {
  std::vector<BondRecord> out;
  for (const ContactRecord& r : contacts())
    if (r.bond == kBonded) out.push_back({r.gi, r.gj, kBonded});
  for (const auto& [key, state] : memory_host_)
    out.push_back({static_cast<GlobalId>(key.lo), static_cast<GlobalId>(key.hi), state});
  return out;
}

void Engine::restore_bonds(const std::vector<BondRecord>& bonds) {
  if (!has_bonds(ball_law()))
    throw std::invalid_argument("restoring bonds needs a contact model with bonds");
  with_backend(settings_.backend, [&](auto exec) {
    if (rebuild_pending_) rebuild(exec);
  });
  // Pair index of every (gi, gj) of the current list: the pair is held by the ball of the
  // smaller global id (kernels/neighbour_list.hpp).
  const PairList pairs = std::visit([](const auto& c) { return c.set().pairs; }, contacts_);
  auto offset = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pairs.offset);
  auto second = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pairs.second);
  auto local_of = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), particles_.local_of);
  const auto held = static_cast<GlobalId>(local_of.extent(0));
  auto find = [&](GlobalId a, GlobalId b) {
    const GlobalId lo = std::min(a, b), hi = std::max(a, b);
    if (pairs.count == 0 || lo < 0 || hi >= held || local_of(lo) < 0 || local_of(hi) < 0) return -1;
    const int i = local_of(lo), j = local_of(hi);
    for (int q = offset(i); q < offset(i + 1); ++q)
      if (second(q) == j) return q;
    return -1;
  };
  std::vector<int> bonded;
  std::vector<PairKey> broken, removed;
  for (const BondRecord& b : bonds) {
    if (b.state == kBonded) {
      const int k = find(b.gi, b.gj);
      if (k < 0)
        throw std::runtime_error("bond between balls " + std::to_string(b.gi) + " and " +
                                 std::to_string(b.gj) +
                                 " is not within the neighbour cut-off of the restored state");
      bonded.push_back(k);
    } else {
      (b.state == kBroken ? broken : removed).push_back(pair_key(b.gi, b.gj));
    }
  }
  std::visit([&](auto& c) { c.set_bond_state(bonded, kBonded, particles_); }, contacts_);
  if (!broken.empty()) remember_bonds(broken, kBroken);
  if (!removed.empty()) remember_bonds(removed, kRemoved);
  // Remembered pairs in the current list take their state now.
  std::vector<int> now_broken, now_removed;
  for (const BondRecord& b : bonds) {
    if (b.state == kBonded) continue;
    const int k = find(b.gi, b.gj);
    if (k >= 0) (b.state == kBroken ? now_broken : now_removed).push_back(k);
  }
  std::visit(
      [&](auto& c) {
        c.set_bond_state(now_broken, kBroken, particles_);
        c.set_bond_state(now_removed, kRemoved, particles_);
      },
      contacts_);
}

int Engine::pair_count() const {
  return std::visit([](const auto& c) { return c.set().pairs.count; }, contacts_);
}

std::size_t Engine::contact_bytes() const {
  return std::visit([](const auto& c) { return c.bytes(); }, contacts_);
}

CriticalStep Engine::critical_timestep(bool conservative, double horizon) {
  CriticalStep out;
  const Vec3& g = settings_.gravity;
  WallReach reach;
  reach.skin = static_cast<Real>(settings_.skin);
  reach.horizon = static_cast<Real>(horizon);
  reach.accel = static_cast<Real>(std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]));
  with_backend(settings_.backend, [&](auto exec) {
    if (rebuild_pending_) rebuild(exec);
    out = std::visit(
        [&](auto& c) {
          return c.critical_timestep(particles_, box_, device_walls(), wall_laws(), conservative,
                                     reach);
        },
        contacts_);
  });
  // The smallest over every process, and its ball if this process holds it.
  const ValueAt least = comm_->min_at({out.t_crit, global_id(out.ball)});
  out.t_crit = least.value;
  out.ball = local_index(least.id);
  return out;
}

void Engine::scale_radii(double factor) {
  if (!(factor > 0)) throw std::invalid_argument("radius scale factor must be > 0");
  if (clumps_.n > 0) throw std::logic_error("scale_radii: the radii of clump members are fixed");
  auto r = particles_.radius;
  with_backend(settings_.backend,
               [&](auto exec) { engine_kernels::scale_radii(exec, r, particles_.n, factor); });
  const double old_max = max_radius_;
  update_masses();
  if (max_radius_ > old_max) growth_since_build_ += max_radius_ - old_max;
  if (growth_since_build_ > 0.5 * settings_.skin) rebuild_pending_ = true;
}

void Engine::set_radii(const std::vector<double>& r) {
  if (clumps_.n > 0) throw std::logic_error("set_radii: the radii of clump members are fixed");
  if (r.size() != static_cast<std::size_t>(particles_.n))
    throw std::invalid_argument("set_radii: one radius per ball expected");
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), particles_.radius);
  double grow = 0;
  for (int i = 0; i < particles_.n; ++i) {
    grow = std::max(grow, r[i] - h(i));
    h(i) = static_cast<Real>(r[i]);
  }
  Kokkos::deep_copy(particles_.radius, h);
  update_masses();
  growth_since_build_ += grow;
  if (growth_since_build_ > 0.5 * settings_.skin) rebuild_pending_ = true;
}

void Engine::replicate(int nx, int ny, int nz) {
  const int reps[3] = {nx, ny, nz};
  for (int a = 0; a < 3; ++a) {
    if (reps[a] < 1) throw std::invalid_argument("replication counts must be >= 1");
    if (reps[a] > 1 && !box_.periodic[a])
      throw std::invalid_argument("replication needs a periodic axis");
  }
  const auto x = positions();
  const auto v = velocities();
  const auto w = angular_velocities();
  const auto r = radii();
  BallInput in;
  for (int c = 0; c < nz; ++c)
    for (int b = 0; b < ny; ++b)
      for (int a = 0; a < nx; ++a)
        for (std::size_t i = 0; i < x.size(); ++i) {
          in.x.push_back(
              {x[i][0] + a * box_.len[0], x[i][1] + b * box_.len[1], x[i][2] + c * box_.len[2]});
          in.r.push_back(r[i]);
          in.v.push_back(v[i]);
          in.w.push_back(w[i]);
        }
  for (int a = 0; a < 3; ++a) {
    box_.len[a] *= reps[a];
    settings_.box_hi[a] = settings_.box_lo[a] + box_.len[a];
  }
  // Copies start without contact history, so the balls can be put in spatial order.
  sort_spatially(in, 2.0 * max_radius_);
  Engine fresh(settings_, in, walls_);
  fresh.dt_ = dt_;
  fresh.time_ = time_;
  fresh.step_ = step_;
  *this = std::move(fresh);
}

std::vector<WallLoad> Engine::wall_loads() {
  std::vector<WallLoad> loads;
  with_backend(settings_.backend, [&](auto exec) {
    const WallSet ws = device_walls();
    const double gap = platen_gap();
    double cylinder_radius = 0;
    for (const WallState& w : walls_)
      if (w.active && w.type == kCylinder) cylinder_radius = w.radius;
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      WallLoad load;
      if (walls_[w].active) {
        const WallSums s = wall_sums(exec, particles_, ws.wall[w], walls_[w].law, wall_state_,
                                     static_cast<int>(w), static_cast<Real>(dt_));
        // This process's part of the wall's load, combined over every process.
        double part[] = {s.force[0], s.force[1], s.force[2],     s.radial,
                         s.contacts, s.stored,   s.magnitude_sum};
        comm_->sum(part);
        load.force = {part[0], part[1], part[2]};
        load.normal = part[3];
        load.contacts = static_cast<int>(part[4]);
        load.stored_energy = part[5];
        load.force_magnitude_sum = part[6];
        // SPEC 6: platen area = current sample cross-section; cylinder 2 pi R H.
        if (walls_[w].type == kPlaten) {
          const double r = cylinder_radius > 0 ? cylinder_radius : walls_[w].radius;
          load.area = std::numbers::pi * r * r;
        } else {
          const double h = gap > 0 ? gap : walls_[w].height;
          load.area = 2.0 * std::numbers::pi * walls_[w].radius * h;
        }
        load.stress = load.area > 0 ? load.normal / load.area : 0.0;
      }
      loads.push_back(load);
    }
  });
  return loads;
}

Measurements Engine::measure() {
  Measurements m;
  with_backend(settings_.backend, [&](auto exec) {
    LastStep last;
    last.dt = static_cast<Real>(dt_);
    last.alpha = static_cast<Real>(settings_.local_damping);
    for (int a = 0; a < 3; ++a) last.gravity[a] = static_cast<Real>(settings_.gravity[a]);
    BallSums bs = ball_sums(exec, particles_, last);
    const BallSums cs = clump_sums(exec, clumps_);
    bs.kinetic += cs.kinetic, bs.rotational += cs.rotational, bs.net_force += cs.net_force;
    PairSums ps = std::visit([](auto& c) { return c.sums(); }, contacts_);
    // This process's parts, combined over every process (engine/comm.hpp).
    const int local_bodies = particles_.n - member_count() + clumps_.n;  // free balls, clumps
    double part[] = {bs.kinetic,
                     bs.rotational,
                     bs.net_force,
                     bs.potential,
                     bs.excess,
                     ps.touching,
                     ps.force_sum,
                     ps.stored,
                     ps.bonded,
                     ps.removed,
                     static_cast<double>(particles_.n),
                     static_cast<double>(local_bodies)};
    comm_->sum(part);
    bs = {part[0], part[1], part[2], part[3], part[4]};
    ps = {part[5], part[6], part[7], part[8], part[9]};
    const double n = part[10], bodies = part[11];
    m.bonds = static_cast<int>(ps.bonded);
    m.removed_bonds = static_cast<int>(ps.removed);
    m.broken_bonds = static_cast<std::int64_t>(breaks_.size());
    m.kinetic_energy = bs.kinetic + bs.rotational;
    m.potential_energy = bs.potential;
    m.step_energy_excess = bs.excess;
    m.stored_energy = ps.stored;
    m.contacts = static_cast<int>(ps.touching);
    double force_sum = ps.force_sum, force_count = ps.touching;
    m.walls = wall_loads();
    for (const WallLoad& load : m.walls) {
      m.stored_energy += load.stored_energy;
      force_sum += load.force_magnitude_sum;
      force_count += load.contacts;
    }
    m.mean_unbalanced = bodies > 0 ? bs.net_force / bodies : 0.0;
    double largest[] = {max_net_force(exec, particles_, clumps_)};
    comm_->max(largest);
    m.max_unbalanced = largest[0];
    m.mean_contact_force = force_count > 0 ? force_sum / force_count : 0.0;
    m.unbalanced_ratio = m.mean_contact_force > 0 ? m.mean_unbalanced / m.mean_contact_force : 0.0;
    m.coordination = n > 0 ? 2.0 * ps.touching / n : 0.0;
  });
  return m;
}

int Engine::balls_behind_platen(int wall) {
  const WallState& w = walls_.at(static_cast<std::size_t>(wall));
  if (!w.active || w.type != kPlaten) return 0;
  int count = 0;
  auto p = particles_;
  with_backend(settings_.backend, [&](auto exec) {
    count = engine_kernels::count_behind(exec, p, w.point, w.normal);
  });
  return static_cast<int>(comm_->sum(static_cast<std::int64_t>(count)));
}

OverlapSite Engine::largest_overlap() {
  OverlapSite site;
  const auto pair =
      std::visit([&](const auto& c) { return c.overlap_peak(particles_); }, contacts_);
  site.ratio = pair.ratio, site.ball = pair.i, site.other = pair.j;
  with_backend(settings_.backend, [&](auto exec) {
    const WallSet ws = device_walls();
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      if (!walls_[w].active) continue;
      const OverlapPeak peak = wall_overlap_peak(exec, particles_, ws.wall[w]);
      if (peak.ratio > site.ratio) {
        site = {peak.ratio, peak.index, -1, static_cast<int>(w)};
      }
    }
  });
  // The largest over every process; where it is, if this process holds that ball.
  const GlobalId here = global_id(site.ball);
  const ValueAt largest = comm_->max_at({site.ratio, here});
  if (largest.id != here) site = {largest.value, local_index(largest.id), -1, -1};
  site.ratio = largest.value;
  return site;
}

std::vector<Vec3> Engine::positions() const { return to_vec3(particles_.x, particles_.n); }
std::vector<Vec3> Engine::velocities() const { return to_vec3(particles_.v, particles_.n); }
std::vector<Vec3> Engine::angular_velocities() const { return to_vec3(particles_.w, particles_.n); }
std::vector<double> Engine::radii() const {
  auto h = host_copy(particles_.radius);
  return std::vector<double>(h.data(), h.data() + particles_.n);
}
std::vector<double> Engine::masses() const {
  auto h = host_copy(particles_.mass);
  return std::vector<double>(h.data(), h.data() + particles_.n);
}
void Engine::set_velocities(const std::vector<Vec3>& v) { from_vec3(particles_.v, v); }
void Engine::set_angular_velocities(const std::vector<Vec3>& w) { from_vec3(particles_.w, w); }
void Engine::set_positions(const std::vector<Vec3>& x) {
  std::vector<Vec3> inside = x;
  for (auto& p : inside)
    for (int a = 0; a < 3; ++a) p[a] = box_.wrap_far(a, p[a]);
  from_vec3(particles_.x, inside);
  rebuild_pending_ = true;
}

std::vector<int> Engine::contact_counts() const { return contact_counts(contacts()); }

std::vector<int> Engine::contact_counts(const std::vector<ContactRecord>& ball_contacts) const {
  std::vector<int> count(particles_.n, 0);
  for (const ContactRecord& c : ball_contacts) ++count[c.i], ++count[c.j];
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    if (!walls_[w].active) continue;
    auto f = host_copy(wall_state_.force[w]);
    for (int b = 0; b < particles_.n; ++b)
      if (f(b, 0) != 0 || f(b, 1) != 0 || f(b, 2) != 0) ++count[b];
  }
  return count;
}

std::vector<Engine::ContactRecord> Engine::contacts() const {
  return std::visit([&](const auto& c) { return c.records(particles_); }, contacts_);
}

}  // namespace dem
