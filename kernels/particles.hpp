// Structure-of-arrays ball storage (ARCHITECTURE.md, Storage). Arrays are indexed by the
// ball's local index; `gid` holds its global id, which contacts are keyed by, and `local_of`
// maps a global id back to the local index.
//
// Local and ghost balls (issue 35, the communication seam of engine/comm.hpp): indices
// [0, n) are the balls this process owns, which it integrates, measures and reduces over;
// [n, n + n_ghost) are ghosts, copies of other processes' balls near this one's, which are
// binned and are partners in the pair list (never its first member) but never move here.
// The serial implementation holds no ghosts (n_ghost = 0); filling and refreshing them, and
// returning their pair forces to the owner, is the distributed implementation's work.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "kernels/types.hpp"

namespace dem {

inline constexpr int kFixedBody = -2;

struct ParticleViews {
  int n = 0;        // local (owned) balls
  int n_ghost = 0;  // ghost balls after them
  int stored() const { return n + n_ghost; }
  GidView gid;       // global id of each ball
  IntView local_of;  // local index of each global id, -1 where none (map_global_ids)
  Vec3View x;        // m, position (whole steps)
  Vec3View v;        // m/s, velocity (half steps)
  Vec3View w;        // rad/s, angular velocity (half steps)
  Vec3View f;        // N, net force of the last step (before damping)
  Vec3View m;        // N m, net moment of the last step (before damping)
  Vec3View x_ref;    // m, position at the last neighbour-list build
  RealView radius;   // m
  RealView mass;     // kg (density scaling applied)
  RealView inertia;  // kg m^2, 2/5 m R^2 for a sphere
  IntView body;      // clump of the ball (kernels/clump_motion.hpp), -1 for a free ball,
                     // kFixedBody for a ball that never moves (docs/ball-files.md)

  // `local` balls and `ghosts` after them, global ids 0..local+ghosts-1 in storage order
  // (map_global_ids gives the map of any other ids).
  void allocate(int local, int ghosts = 0) {
    n = local;
    n_ghost = ghosts;
    const int count = local + ghosts;
    gid = GidView("gid", count);
    local_of = IntView("local_of_gid", count);
    {
      auto g = Kokkos::create_mirror_view(gid);
      auto l = Kokkos::create_mirror_view(local_of);
      for (int i = 0; i < count; ++i) g(i) = i, l(i) = i;
      Kokkos::deep_copy(gid, g);
      Kokkos::deep_copy(local_of, l);
    }
    x = Vec3View("x", count);
    v = Vec3View("v", count);
    w = Vec3View("w", count);
    f = Vec3View("f", count);
    m = Vec3View("m", count);
    x_ref = Vec3View("x_ref", count);
    radius = RealView("radius", count);
    mass = RealView("mass", count);
    inertia = RealView("inertia", count);
    body = IntView("body", count);
    Kokkos::deep_copy(body, -1);
  }
  // Calls visit(view) for every array indexed by local index (not local_of, which is
  // indexed by global id): the one list of a ball's state (Engine::reorder_balls gathers
  // them all, bytes() counts them).
  template <class F>
  void each_ball_array(F&& visit) {
    each_ball_array_of(*this, visit);
  }
  template <class F>
  void each_ball_array(F&& visit) const {
    each_ball_array_of(*this, visit);
  }
  // Bytes of the arrays above.
  std::size_t bytes() const {
    std::size_t sum = local_of.span() * sizeof(int);
    each_ball_array([&sum](const auto& view) {
      sum += view.span() * sizeof(typename std::decay_t<decltype(view)>::value_type);
    });
    return sum;
  }

 private:
  template <class Self, class F>
  static void each_ball_array_of(Self& p, F& visit) {
    visit(p.gid), visit(p.x), visit(p.v), visit(p.w), visit(p.f), visit(p.m), visit(p.x_ref);
    visit(p.radius), visit(p.mass), visit(p.inertia), visit(p.body);
  }
};

// The map from global id to local index for `gid`: a dense array over [0, largest id] (the
// ids of one process are 0..n-1, whatever their order), -1 for an id not held. Host work, at
// set-up, restore and reordering. Throws on a negative or repeated id.
inline IntView map_global_ids(const GidView& gid) {
  auto ids = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), gid);
  GlobalId top = -1;
  for (std::size_t i = 0; i < ids.extent(0); ++i) {
    if (ids(i) < 0)
      throw std::invalid_argument("ball " + std::to_string(i) + ": negative global id");
    top = ids(i) > top ? ids(i) : top;
  }
  IntView map("local_of_gid", static_cast<std::size_t>(top + 1));
  auto h = Kokkos::create_mirror_view(map);
  Kokkos::deep_copy(h, -1);
  for (std::size_t i = 0; i < ids.extent(0); ++i) {
    if (h(ids(i)) >= 0)
      throw std::invalid_argument("global id " + std::to_string(ids(i)) + " held by balls " +
                                  std::to_string(h(ids(i))) + " and " + std::to_string(i));
    h(ids(i)) = static_cast<int>(i);
  }
  Kokkos::deep_copy(map, h);
  return map;
}

}  // namespace dem
