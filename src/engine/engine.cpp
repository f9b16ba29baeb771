#include "engine/engine.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "kernels/binning.hpp"
#include "kernels/contact/pair_forces.hpp"
#include "kernels/measure.hpp"
#include "pack/spatial_order.hpp"

namespace dem {

namespace {

template <class View>
auto host_copy(const View& v) {
  return Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
}

std::vector<Vec3> to_vec3(const Vec3View& v, int n) {
  auto h = host_copy(v);
  std::vector<Vec3> out(n);
  for (int i = 0; i < n; ++i) out[i] = {h(i, 0), h(i, 1), h(i, 2)};
  return out;
}

void from_vec3(const Vec3View& v, const std::vector<Vec3>& src) {
  auto h = Kokkos::create_mirror_view(v);
  for (std::size_t i = 0; i < src.size(); ++i)
    for (int a = 0; a < 3; ++a) h(i, a) = static_cast<Real>(src[i][a]);
  Kokkos::deep_copy(v, h);
}

}  // namespace

Engine::Engine(const EngineSettings& settings, const BallInput& balls, std::vector<WallState> walls)
    : settings_(settings), walls_(std::move(walls)) {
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
  particles_.allocate(n);
  auto gid = Kokkos::create_mirror_view(particles_.gid);
  auto rad = Kokkos::create_mirror_view(particles_.radius);
  for (int i = 0; i < n; ++i) {
    gid(i) = i;
    rad(i) = balls.r[i];
  }
  Kokkos::deep_copy(particles_.gid, gid);
  Kokkos::deep_copy(particles_.radius, rad);
  std::vector<Vec3> x = balls.x;
  for (auto& p : x)
    for (int a = 0; a < 3; ++a) p[a] = box_.wrap_far(a, p[a]);
  from_vec3(particles_.x, x);
  if (!balls.v.empty()) from_vec3(particles_.v, balls.v);
  if (!balls.w.empty()) from_vec3(particles_.w, balls.w);
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    wall_state_.history[w] = LinearLaw::allocate(n);
    wall_state_.force[w] = Vec3View("wall_force", n);
  }
  update_masses();
}

void Engine::update_masses() {
  const double density = settings_.density;
  auto p = particles_;
  with_backend(settings_.backend, [&](auto exec) {
    using Exec = decltype(exec);
    Kokkos::parallel_for(
        "update_masses", Kokkos::RangePolicy<Exec>(exec, 0, p.n), KOKKOS_LAMBDA(const int i) {
          const Real r = p.radius(i);
          p.mass(i) = static_cast<Real>(density * 4.0 / 3.0 * std::numbers::pi * r * r * r);
          p.inertia(i) = Real(0.4) * p.mass(i) * r * r;
        });
    max_radius_ = parallel_max(
        exec, p.n, KOKKOS_LAMBDA(int i) { return p.radius(i); });
  });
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

WallLaws<LinearLaw> Engine::wall_laws() const {
  WallLaws<LinearLaw> laws;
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

double Engine::platen_gap() const {
  const int t = wall_index("top"), b = wall_index("bottom");
  if (t < 0 || b < 0) return 0.0;
  double d = 0;
  for (int a = 0; a < 3; ++a) d += (walls_[t].point[a] - walls_[b].point[a]) * walls_[b].normal[a];
  return std::abs(d);
}

Vec3 Engine::box_lo() const { return {box_.lo[0], box_.lo[1], box_.lo[2]}; }
Vec3 Engine::box_length() const { return {box_.len[0], box_.len[1], box_.len[2]}; }

template <class Exec>
void Engine::rebuild(const Exec& exec) {
  const int n = particles_.n;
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
      const double hi = n ? parallel_max(
                                exec, n, KOKKOS_LAMBDA(int i) { return x(i, a); })
                          : 0;
      const double lo = n ? -parallel_max(
                                exec, n, KOKKOS_LAMBDA(int i) { return -x(i, a); })
                          : 0;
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
  spare_.pairs = build_pair_list(exec, particles_, box_, grid, bins, skin);
  spare_.reverse = build_reverse_index(exec, n, spare_.pairs);
  spare_.reserve(spare_.pairs.count);
  carry_history(exec, set_, spare_);
  std::swap(set_, spare_);
  Kokkos::deep_copy(exec, particles_.x_ref, particles_.x);
  exec.fence();
  growth_since_build_ = 0;
  ++builds_;
  rebuild_pending_ = false;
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
  const WallLaws<LinearLaw> laws = wall_laws();
  const Real half_skin = 0.5 * settings_.skin;
  for (std::int64_t s = 0; s < steps; ++s) {
    if (rebuild_pending_) rebuild(exec);
    compute_pair_forces(exec, settings_.ball_law, particles_, set_, box_, dt_);
    const WallSet ws = device_walls();
    const Box next = deformed_box(mp);
    const double d2 = integrate(exec, particles_, set_, ws, laws, wall_state_, next, mp);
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
}

CriticalStep Engine::critical_timestep(bool conservative) {
  CriticalStep out;
  with_backend(settings_.backend, [&](auto exec) {
    if (rebuild_pending_) rebuild(exec);
    out = ::dem::critical_timestep(exec, particles_, set_, settings_.ball_law, box_, device_walls(),
                                   wall_laws(), conservative);
  });
  return out;
}

void Engine::scale_radii(double factor) {
  if (!(factor > 0)) throw std::invalid_argument("radius scale factor must be > 0");
  auto r = particles_.radius;
  with_backend(settings_.backend, [&](auto exec) {
    Kokkos::parallel_for(
        "scale_radii", Kokkos::RangePolicy<decltype(exec)>(exec, 0, particles_.n),
        KOKKOS_LAMBDA(const int i) { r(i) *= static_cast<Real>(factor); });
    exec.fence();
  });
  const double old_max = max_radius_;
  update_masses();
  if (max_radius_ > old_max) growth_since_build_ += max_radius_ - old_max;
  if (growth_since_build_ > 0.5 * settings_.skin) rebuild_pending_ = true;
}

void Engine::set_radii(const std::vector<double>& r) {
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

Measurements Engine::measure() {
  Measurements m;
  with_backend(settings_.backend, [&](auto exec) {
    const BallSums bs = ball_sums(exec, particles_);
    const PairSums ps = pair_sums(exec, settings_.ball_law, set_);
    m.kinetic_energy = bs.kinetic + bs.rotational;
    m.stored_energy = ps.stored;
    m.contacts = static_cast<int>(ps.touching);
    double force_sum = ps.force_sum, force_count = ps.touching;
    const WallSet ws = device_walls();
    const double gap = platen_gap();
    double cylinder_radius = 0;
    for (const WallState& w : walls_)
      if (w.active && w.type == kCylinder) cylinder_radius = w.radius;
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      WallLoad load;
      if (walls_[w].active) {
        const WallSums s = wall_sums(exec, particles_, ws.wall[w], walls_[w].law, wall_state_,
                                     static_cast<int>(w));
        load.force = {s.force[0], s.force[1], s.force[2]};
        load.normal = s.radial;
        load.contacts = static_cast<int>(s.contacts);
        m.stored_energy += s.stored;
        force_sum += s.magnitude_sum;
        force_count += s.contacts;
        double area = 0;
        if (walls_[w].type == kPlaten) {
          const double r = cylinder_radius > 0 ? cylinder_radius : walls_[w].radius;
          area = std::numbers::pi * r * r;
        } else {
          const double h = gap > 0 ? gap : walls_[w].height;
          area = 2.0 * std::numbers::pi * walls_[w].radius * h;
        }
        load.stress = area > 0 ? load.normal / area : 0.0;
      }
      m.walls.push_back(load);
    }
    const int n = particles_.n;
    m.mean_unbalanced = n ? bs.net_force / n : 0.0;
    m.mean_contact_force = force_count > 0 ? force_sum / force_count : 0.0;
    m.unbalanced_ratio = m.mean_contact_force > 0 ? m.mean_unbalanced / m.mean_contact_force : 0.0;
    m.coordination = n ? 2.0 * ps.touching / n : 0.0;
  });
  return m;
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

std::vector<Engine::ContactRecord> Engine::contacts() const {
  std::vector<ContactRecord> out;
  const int count = set_.pairs.count;
  if (count == 0) return out;
  auto first = host_copy(set_.pairs.first);
  auto second = host_copy(set_.pairs.second);
  auto force = host_copy(set_.results.force);
  auto shear = host_copy(set_.history.shear);
  auto overlap = host_copy(set_.results.overlap);
  for (int k = 0; k < count; ++k) {
    if (!(overlap(k) > 0)) continue;
    out.push_back({first(k),
                   second(k),
                   {force(k, 0), force(k, 1), force(k, 2)},
                   {shear(k, 0), shear(k, 1), shear(k, 2)},
                   overlap(k)});
  }
  return out;
}

}  // namespace dem
