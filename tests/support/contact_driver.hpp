// Single-contact drivers for the bitumen-law tests: one contact of a composed law
// (kernels/contact/composed_law.hpp) advanced step by step with a hand-made geometry, and an
// independent reference Burgers element written from the SPEC 5.4 formulas (not from
// kernels/contact/burgers.hpp) for comparisons.
//
// The law runs in a one-iteration kernel of the default execution space, so the tests also
// work where the history lives in device memory; the history is read through host copies.
#pragma once

#include <cmath>
#include <type_traits>

#include <Kokkos_Core.hpp>

#include "engine/ball_law.hpp"
#include "kernels/contact_set.hpp"

namespace dem::testing {

inline ContactGeometry contact_geometry(V3 n, double overlap, V3 vrel = {0, 0, 0},
                                        double radius = 1e-3) {
  ContactGeometry g;
  g.n = n;
  g.overlap = static_cast<Real>(overlap);
  g.li = g.lj = static_cast<Real>(radius - 0.5 * overlap);
  g.vrel = vrel;
  g.spin = V3{0, 0, 0};
  g.m_eff = 0;
  g.point = V3{0, 0, 0};
  g.gi = 0;
  g.gj = 1;
  return g;
}

// Host builds run the one-iteration kernels on Serial (no thread wake-up per step).
#if defined(KOKKOS_ENABLE_SERIAL)
using DriverSpace = std::conditional_t<std::is_same_v<MemSpace, Kokkos::HostSpace>, Kokkos::Serial,
                                       Kokkos::DefaultExecutionSpace>;
#else
using DriverSpace = Kokkos::DefaultExecutionSpace;
#endif
using DriverPolicy = Kokkos::RangePolicy<DriverSpace>;

template <class View>
auto host_value(const View& v) {
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
  if constexpr (View::rank == 0)
    return h();
  else
    return h(0);
}

inline V3 host_vec(const Vec3View& v) {
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
  return V3{h(0, 0), h(0, 1), h(0, 2)};
}

// One contact (index 0 of a history of capacity 1) of `Law`.
template <class Law>
class ContactDriver {
 public:
  using History = typename Law::History;

  ContactDriver(const Law& law, double dt)
      : law_(law),
        dt_(static_cast<Real>(dt)),
        h_(allocate_history<Law>(1, draws_bond_strengths(law))),
        out_("driver_out") {
    if constexpr (Law::kBonds) {
      law_.bonds.log.events = Kokkos::View<BreakEvent*, MemSpace>("driver_breaks", 16);
      law_.bonds.log.count = Kokkos::View<int, MemSpace>("driver_break_count");
    }
    law_.prepare(dt_);
    reset_history();
  }

  // Law::reset on the contact's history. (Not in the constructor itself: nvcc allows device
  // lambdas only in functions whose address can be taken.)
  void reset_history() {
    auto h = h_;
    Kokkos::parallel_for(
        "driver_reset", DriverPolicy(0, 1), KOKKOS_LAMBDA(int) { Law::reset(h, 0); });
    DriverSpace().fence();
  }

  // law.force(h, 0, g, dt): the force on the second entity.
  V3 force(const ContactGeometry& g) {
    auto law = law_;
    auto h = h_;
    auto out = out_;
    const Real dt = dt_;
    Kokkos::parallel_for(
        "driver_force", DriverPolicy(0, 1), KOKKOS_LAMBDA(int) {
          const V3 f = law.force(h, 0, g, dt);
          out(0) = f.x, out(1) = f.y, out(2) = f.z;
        });
    Kokkos::deep_copy(host_out_, out_);
    return V3{host_out_(0), host_out_(1), host_out_(2)};
  }

  // Bonds the contact with the law's strengths (gids 0 and 1).
  void bond() {
    if constexpr (Law::kBonds) {
      auto h = h_;
      const BondStrength s = law_.bonds.strength;
      Kokkos::parallel_for(
          "driver_bond", DriverPolicy(0, 1), KOKKOS_LAMBDA(int) { make_bond(s, h.b, 0, 0, 1); });
      Kokkos::fence();
    }
  }

  Real normal_stiffness() {
    auto law = law_;
    auto h = h_;
    auto out = out_;
    Kokkos::parallel_for(
        "driver_stiffness", DriverPolicy(0, 1),
        KOKKOS_LAMBDA(int) { out(0) = law.normal_stiffness(h, 0); });
    return host_value(out_);
  }

  // law.engaged(h, 0, U): whether the pair exerts force (the pair loop skips it otherwise).
  bool engaged(double overlap) {
    auto law = law_;
    auto h = h_;
    auto out = out_;
    const Real u = static_cast<Real>(overlap);
    Kokkos::parallel_for(
        "driver_engaged", DriverPolicy(0, 1),
        KOKKOS_LAMBDA(int) { out(0) = law.engaged(h, 0, u) ? 1 : 0; });
    return host_value(out_) != 0;
  }

  int bond_state() const {
    if constexpr (Law::kBonds)
      return host_value(h_.b.state);
    else
      return kUnbonded;
  }
  int break_count() const { return host_value(law_.bonds.log.count); }
  BreakEvent last_break() const {
    auto e = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), law_.bonds.log.events);
    return e(break_count() - 1);
  }
  V3 stored_shear() const { return host_vec(h_.s.f); }

  const History& history() const { return h_; }
  const Law& law() const { return law_; }

 private:
  Law law_;
  Real dt_;
  History h_;
  Kokkos::View<Real[3], MemSpace> out_;
  typename Kokkos::View<Real[3], MemSpace>::HostMirror host_out_ = Kokkos::create_mirror_view(out_);
};

// Reference Burgers element, SPEC 5.4 written out: force f (> 0 resisting a positive
// displacement) and Kelvin displacement uk, advanced by a displacement increment du.
struct ReferenceBurgers {
  double km, cm, kk, ck;
  double f = 0, uk = 0;

  void step(double du, double dt) {
    const double a = 1 + kk * dt / (2 * ck);
    const double b = 1 - kk * dt / (2 * ck);
    const double c = dt / (2 * ck * a) + 1 / km + dt / (2 * cm);
    const double d = dt / (2 * ck * a) - 1 / km + dt / (2 * cm);
    const double f_new = (du + (1 - b / a) * uk - d * f) / c;
    uk = (b * uk + dt / (2 * ck) * (f_new + f)) / a;
    f = f_new;
  }
  void relax() { f = uk = 0; }
};

inline BurgersParams burgers_params(double km, double cm, double kk, double ck) {
  return {static_cast<Real>(km), static_cast<Real>(cm), static_cast<Real>(kk),
          static_cast<Real>(ck)};
}

}  // namespace dem::testing
