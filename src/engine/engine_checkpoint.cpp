// Engine::checkpoint / Engine::restore: every piece of mutable engine state as host arrays.
// The pair list is restored as saved (not rebuilt), with x_ref and the displacement since
// the last build, so the next rebuild happens at the same step as in an uninterrupted run.
#include <algorithm>
#include <stdexcept>

#include "engine/engine.hpp"
#include "engine/host_views.hpp"

namespace dem {

using engine_detail::from_named;
using engine_detail::from_vec3;
using engine_detail::host_copy;
using engine_detail::to_named;
using engine_detail::to_vec3;

namespace {

// The clump arrays by name, in a fixed order (visitor for save and restore).
template <class F>
void each_clump_array(const ClumpViews& c, F&& f) {
  f("x", c.x);
  f("v", c.v);
  f("angular_momentum", c.L);
  f("angular_velocity", c.w);
  f("orientation", c.q);
  f("inverse_inertia", c.inv_inertia);
  f("mass", c.mass);
  f("force", c.f);
  f("moment", c.m);
}

}  // namespace

EngineCheckpoint Engine::checkpoint() const {
  const int n = particles_.n;
  EngineCheckpoint s;
  s.x = to_vec3(particles_.x, n);
  s.v = to_vec3(particles_.v, n);
  s.w = to_vec3(particles_.w, n);
  s.x_ref = to_vec3(particles_.x_ref, n);
  s.f = to_vec3(particles_.f, n);
  s.m = to_vec3(particles_.m, n);
  s.radius = radii();
  auto gid = host_copy(particles_.gid);
  auto body = host_copy(particles_.body);
  for (int i = 0; i < n; ++i) {
    s.gid.push_back(gid(i));
    s.body.push_back(body(i));
  }
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const WallState& ws = walls_[w];
    s.wall_names.push_back(ws.name);
    s.wall_point.push_back(ws.point);
    s.wall_velocity.push_back(ws.velocity);
    s.wall_radius.push_back(ws.radius);
    s.wall_radial_velocity.push_back(ws.radial_velocity);
    s.wall_active.push_back(ws.active ? 1 : 0);
    s.wall_shear.push_back(to_vec3(wall_state_.history[w].shear, n));
    s.wall_force.push_back(to_vec3(wall_state_.force[w], n));
  }
  s.contacts = std::visit([](const auto& c) { return c.save(); }, contacts_);
  s.bond_memory = memory_host_;
  s.breaks = breaks_;
  if (clumps_.n > 0) {
    each_clump_array(clumps_, [&](const char* name, const auto& view) {
      s.clumps.push_back(to_named(name, view, clumps_.n));
    });
    s.clumps.push_back(to_named("offset", clumps_.offset, clumps_.n + 1));
    const int members = static_cast<int>(clumps_.member.extent(0));
    s.clumps.push_back(to_named("member", clumps_.member, members));
    s.clumps.push_back(to_named("body_offset", clumps_.body_offset, members));
    s.member_mass_share = member_mass_share_;
  }
  s.box_lo = box_lo();
  s.box_length = box_length();
  s.time = time_;
  s.timestep = dt_;
  s.growth_since_build = growth_since_build_;
  s.local_damping = settings_.local_damping;
  s.friction = friction();
  s.step = step_;
  s.builds = builds_;
  s.bonds_beyond_cutoff = bonds_beyond_cutoff_;
  s.rebuild_pending = rebuild_pending_;
  return s;
}

void Engine::restore(const EngineCheckpoint& s) {
  const int n = particles_.n;
  const std::size_t un = static_cast<std::size_t>(n);
  if (s.x.size() != un || s.v.size() != un || s.w.size() != un || s.x_ref.size() != un ||
      s.radius.size() != un || s.gid.size() != un || s.body.size() != un || s.f.size() != un ||
      s.m.size() != un || s.wall_force.size() != s.wall_shear.size())
    throw std::runtime_error("checkpoint holds " + std::to_string(s.x.size()) +
                             " balls, the scene's engine " + std::to_string(n));
  if (s.wall_names.size() != walls_.size())
    throw std::runtime_error("checkpoint holds " + std::to_string(s.wall_names.size()) +
                             " walls, the scene " + std::to_string(walls_.size()));
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    if (s.wall_names[w] != walls_[w].name)
      throw std::runtime_error("checkpoint wall " + std::to_string(w) + " is '" + s.wall_names[w] +
                               "', the scene's '" + walls_[w].name + "'");
    WallState& ws = walls_[w];
    ws.point = s.wall_point[w];
    ws.velocity = s.wall_velocity[w];
    ws.radius = s.wall_radius[w];
    ws.radial_velocity = s.wall_radial_velocity[w];
    ws.active = s.wall_active[w] != 0;
    from_vec3(wall_state_.history[w].shear, s.wall_shear[w]);
    from_vec3(wall_state_.force[w], s.wall_force[w]);
  }
  from_vec3(particles_.x, s.x);
  from_vec3(particles_.v, s.v);
  from_vec3(particles_.w, s.w);
  from_vec3(particles_.x_ref, s.x_ref);
  from_vec3(particles_.f, s.f);
  from_vec3(particles_.m, s.m);
  particles_.gid = GidView("gid", n);  // new views: a contact set keeps the old ones
  auto gid = Kokkos::create_mirror_view(particles_.gid);
  auto rad = Kokkos::create_mirror_view(particles_.radius);
  auto body = Kokkos::create_mirror_view(particles_.body);
  for (int i = 0; i < n; ++i) {
    gid(i) = s.gid[i];
    rad(i) = static_cast<Real>(s.radius[i]);
    body(i) = static_cast<int>(s.body[i]);
  }
  Kokkos::deep_copy(particles_.gid, gid);
  particles_.local_of = map_global_ids(particles_.gid);
  Kokkos::deep_copy(particles_.radius, rad);
  Kokkos::deep_copy(particles_.body, body);
  has_fixed_ = std::find(s.body.begin(), s.body.end(), kFixedBody) != s.body.end();

  clumps_ = ClumpViews{};
  member_mass_share_.clear();
  if (!s.clumps.empty()) {
    auto find = [&](const std::string& name) -> const NamedArray& {
      for (const NamedArray& a : s.clumps)
        if (a.name == name) return a;
      throw std::runtime_error("checkpoint: clump array '" + name + "' is missing");
    };
    const NamedArray& offset = find("offset");
    const int count = static_cast<int>(offset.integer.size()) - 1;
    const int members = static_cast<int>(find("member").integer.size());
    ClumpViews c;
    c.allocate(count, members);
    each_clump_array(
        c, [&](const char* name, const auto& view) { from_named(find(name), view, count); });
    from_named(offset, c.offset, count + 1);
    from_named(find("member"), c.member, members);
    from_named(find("body_offset"), c.body_offset, members);
    clumps_ = c;
    member_mass_share_ = s.member_mass_share;
  }
  update_masses();

  std::visit([&](auto& c) { c.restore(s.contacts, particles_); }, contacts_);
  memory_host_ = s.bond_memory;
  remember_bonds({}, 0);  // uploads the restored memory
  breaks_ = s.breaks;
  for (int a = 0; a < 3; ++a) {
    box_.lo[a] = static_cast<Real>(s.box_lo[a]);
    box_.len[a] = static_cast<Real>(s.box_length[a]);
  }
  time_ = s.time;
  dt_ = s.timestep;
  growth_since_build_ = s.growth_since_build;
  settings_.local_damping = s.local_damping;
  set_friction(s.friction);
  step_ = s.step;
  builds_ = s.builds;
  bonds_beyond_cutoff_ = s.bonds_beyond_cutoff;
  rebuild_pending_ = s.rebuild_pending;
}

}  // namespace dem
