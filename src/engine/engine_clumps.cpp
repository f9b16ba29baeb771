// Engine::make_clumps and the clump accessors (engine.hpp, kernels/clump_motion.hpp).
#include <Eigen/Dense>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "clump/clump_template.hpp"
#include "engine/engine.hpp"
#include "engine/host_views.hpp"

namespace dem {

using engine_detail::host_copy;

namespace {

// Unit quaternion (w, x, y, z) of a proper rotation matrix.
std::array<double, 4> quaternion_of(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q = Eigen::Quaterniond(R).normalized();
  return {q.w(), q.x(), q.y(), q.z()};
}

// The world angular momentum of the world angular velocity omega, L = R diag(I) R^T omega:
// the inverse of angular_velocity (kernels/quaternion.hpp), with the same rotations.
V3 angular_momentum(Quat q, V3 omega, V3 inv_inertia) {
  const V3 wb = rotate_inverse(q, omega);
  return rotate(q, V3{wb.x / inv_inertia.x, wb.y / inv_inertia.y, wb.z / inv_inertia.z});
}

}  // namespace

void Engine::make_clumps(const std::vector<std::vector<int>>& groups) {
  if (clumps_.n > 0) throw std::logic_error("make_clumps: the engine already has clumps");
  const int n = particles_.n;
  const std::vector<Vec3> x = positions(), v = velocities();
  const std::vector<double> r = radii();
  std::vector<int> body(n, -1);
  int members = 0;
  for (std::size_t k = 0; k < groups.size(); ++k) {
    if (groups[k].empty())
      throw std::invalid_argument("make_clumps: clump " + std::to_string(k) + " has no members");
    for (int b : groups[k]) {
      if (b < 0 || b >= n)
        throw std::invalid_argument("make_clumps: ball index " + std::to_string(b) +
                                    " out of range");
      if (body[b] >= 0)
        throw std::invalid_argument("make_clumps: ball " + std::to_string(b) + " is in two clumps");
      body[b] = static_cast<int>(k);
    }
    members += static_cast<int>(groups[k].size());
  }
  const int nc = static_cast<int>(groups.size());
  ClumpViews c;
  c.allocate(nc, members);
  auto hx = Kokkos::create_mirror_view(c.x);
  auto hv = Kokkos::create_mirror_view(c.v);
  auto hq = Kokkos::create_mirror_view(c.q);
  auto hinv = Kokkos::create_mirror_view(c.inv_inertia);
  auto hmass = Kokkos::create_mirror_view(c.mass);
  auto hoff = Kokkos::create_mirror_view(c.offset);
  auto hmem = Kokkos::create_mirror_view(c.member);
  auto hbody = Kokkos::create_mirror_view(c.body_offset);
  member_mass_share_.assign(n, 0.0);
  int s = 0;
  for (int k = 0; k < nc; ++k) {
    hoff(k) = s;
    ClumpTemplate t;
    double volume_sum = 0;
    for (int b : groups[k]) {
      t.members.push_back({r[b], x[b]});
      volume_sum += r[b] * r[b] * r[b];
    }
    const MassProperties mp = mass_properties(t, settings_.density);
    Eigen::Matrix3d axes;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) axes(i, j) = mp.axes[i][j];
    const std::array<double, 4> q = quaternion_of(axes);
    Vec3 mean_v{0, 0, 0};
    for (int b : groups[k]) {
      const Eigen::Vector3d d(x[b][0] - mp.centroid[0], x[b][1] - mp.centroid[1],
                              x[b][2] - mp.centroid[2]);
      const Eigen::Vector3d body_d = axes.transpose() * d;
      hmem(s) = b;
      for (int a = 0; a < 3; ++a) {
        hbody(s, a) = body_d(a);
        mean_v[a] += v[b][a] / groups[k].size();
      }
      member_mass_share_[b] = r[b] * r[b] * r[b] / volume_sum;
      ++s;
    }
    for (int a = 0; a < 3; ++a) {
      hx(k, a) = mp.centroid[a];
      hv(k, a) = mean_v[a];
      hinv(k, a) = 1.0 / mp.principal[a];
      hq(k, a + 1) = q[a + 1];
    }
    hq(k, 0) = q[0];
    hmass(k) = mp.mass;
  }
  hoff(nc) = s;
  Kokkos::deep_copy(c.x, hx);
  Kokkos::deep_copy(c.v, hv);
  Kokkos::deep_copy(c.q, hq);
  Kokkos::deep_copy(c.inv_inertia, hinv);
  Kokkos::deep_copy(c.mass, hmass);
  Kokkos::deep_copy(c.offset, hoff);
  Kokkos::deep_copy(c.member, hmem);
  Kokkos::deep_copy(c.body_offset, hbody);
  auto pb = Kokkos::create_mirror_view(particles_.body);
  for (int b = 0; b < n; ++b) pb(b) = body[b];
  Kokkos::deep_copy(particles_.body, pb);
  clumps_ = c;
  apply_member_masses();
  // Members move rigidly from the first step: their velocities are the clump's.
  std::vector<Vec3> vm = v;
  for (int k = 0; k < nc; ++k)
    for (int j = hoff(k); j < hoff(k + 1); ++j)
      for (int a = 0; a < 3; ++a) vm[hmem(j)][a] = hv(k, a);
  set_velocities(vm);
  rebuild_pending_ = true;  // drop the pairs between members of one clump
}

// A member keeps a share of its clump's mass (by volume) and that ball's sphere inertia, for
// the critical timestep and the contact laws' effective masses; its motion is the clump's.
void Engine::apply_member_masses() {
  auto hm = host_copy(particles_.mass);
  auto hi = host_copy(particles_.inertia);
  auto hr = host_copy(particles_.radius);
  auto cm = host_copy(clumps_.mass);
  auto off = host_copy(clumps_.offset);
  auto mem = host_copy(clumps_.member);
  for (int k = 0; k < clumps_.n; ++k)
    for (int j = off(k); j < off(k + 1); ++j) {
      const int b = mem(j);
      hm(b) = static_cast<Real>(member_mass_share_[b] * cm(k));
      hi(b) = static_cast<Real>(0.4 * hm(b) * hr(b) * hr(b));
    }
  Kokkos::deep_copy(particles_.mass, hm);
  Kokkos::deep_copy(particles_.inertia, hi);
}

std::vector<ClumpState> Engine::clumps() const {
  std::vector<ClumpState> out(clumps_.n);
  if (clumps_.n == 0) return out;
  auto x = host_copy(clumps_.x), v = host_copy(clumps_.v), L = host_copy(clumps_.L),
       w = host_copy(clumps_.w), inv = host_copy(clumps_.inv_inertia);
  auto q = host_copy(clumps_.q);
  auto mass = host_copy(clumps_.mass);
  auto off = host_copy(clumps_.offset);
  auto mem = host_copy(clumps_.member);
  for (int k = 0; k < clumps_.n; ++k) {
    ClumpState& c = out[k];
    for (int a = 0; a < 3; ++a) {
      c.x[a] = x(k, a);
      c.v[a] = v(k, a);
      c.angular_momentum[a] = L(k, a);
      c.angular_velocity[a] = w(k, a);
      c.principal_inertia[a] = 1.0 / inv(k, a);
    }
    for (int a = 0; a < 4; ++a) c.q[a] = q(k, a);
    c.mass = mass(k);
    for (int j = off(k); j < off(k + 1); ++j) c.members.push_back(mem(j));
  }
  return out;
}

void Engine::set_clump_spin(int k, const Vec3& omega) {
  if (k < 0 || k >= clumps_.n)
    throw std::invalid_argument("set_clump_spin: no clump " + std::to_string(k));
  auto hq = host_copy(clumps_.q);
  auto inv = host_copy(clumps_.inv_inertia);
  auto hL = host_copy(clumps_.L);
  auto hw = host_copy(clumps_.w);
  // Not Eigen's matrix products: their FMA kernels fused multiplies and adds here despite
  // -ffp-contract=off (tests/unit/test_no_fused_multiply_add.cpp).
  const V3 L =
      angular_momentum(Quat{hq(k, 0), hq(k, 1), hq(k, 2), hq(k, 3)},
                       V3{omega[0], omega[1], omega[2]}, V3{inv(k, 0), inv(k, 1), inv(k, 2)});
  hL(k, 0) = L.x, hL(k, 1) = L.y, hL(k, 2) = L.z;
  for (int a = 0; a < 3; ++a) hw(k, a) = omega[a];
  Kokkos::deep_copy(clumps_.L, hL);
  Kokkos::deep_copy(clumps_.w, hw);
}

std::vector<int> Engine::clump_ids() const {
  auto body = host_copy(particles_.body);
  std::vector<int> out(particles_.n);
  for (int b = 0; b < particles_.n; ++b) out[b] = body(b);
  return out;
}

}  // namespace dem
