// Definitions of BallContacts<Law>; included only by the per-law translation units in
// src/engine/laws/, which instantiate them.
#pragma once

#include <algorithm>
#include <cmath>
#include <tuple>

#include "engine/ball_contacts.hpp"
#include "kernels/contact/pair_forces.hpp"
#include "kernels/rayleigh_timestep.hpp"

namespace dem {

// The kernels of BallContacts as function templates of the execution space: a device lambda
// may not be defined inside the generic lambdas that with_backend() calls.
namespace ball_contacts_detail {

// Marks the bonded pairs of `set` that `pairs` (a list for the balls `p`, matched by global
// ids) lacks; returns how many.
template <class Exec, class Law>
int mark_missing_bonds(const Exec& exec, const ContactSet<Law>& set, const PairList& pairs,
                       const ParticleViews& p, const IntView& missing) {
  int kept = 0;
  auto state = set.history.b.state;
  auto first = set.pairs.first, second = set.pairs.second;
  auto old_gid = set.gid;
  auto local_of = p.local_of;
  auto offset = pairs.offset, next_second = pairs.second;
  const bool have_new = pairs.count > 0;
  Kokkos::parallel_reduce(
      "bonds_missing", Kokkos::RangePolicy<Exec>(exec, 0, set.pairs.count),
      KOKKOS_LAMBDA(const int k, int& acc) {
        missing(k) = 0;
        if (state(k) != kBonded) return;
        // The same balls in the new order, held by the smaller global id (as in the old list).
        const int i = local_of(old_gid(first(k))), j = local_of(old_gid(second(k)));
        bool found = false;
        if (have_new)
          for (int q = offset(i); q < offset(i + 1) && !found; ++q) found = next_second(q) == j;
        if (!found) missing(k) = 1, ++acc;
      },
      kept);
  return kept;
}

// How many of the first `count` pairs are bonded.
template <class Exec, class StateView>
int count_bonded(const Exec& exec, const StateView& state, int count) {
  int bonded = 0;
  Kokkos::parallel_reduce(
      "count_bonded", Kokkos::RangePolicy<Exec>(exec, 0, count),
      KOKKOS_LAMBDA(const int k, int& sum) { sum += state(k) == kBonded; }, bonded);
  return bonded;
}

// Bond state of pair k = (i, j) handed over from another law: carried when that law had
// bonds, else from `memory`; nothing for laws without bonds. (A function, not an
// `if constexpr` in the kernel: device lambdas cannot first-capture variables inside one.)
template <class Law>
KOKKOS_INLINE_FUNCTION void adopt_bond_state(
    [[maybe_unused]] const typename Law::History& hist, [[maybe_unused]] int k,
    [[maybe_unused]] bool carry_bonds, [[maybe_unused]] const BondHistory& old_bonds,
    [[maybe_unused]] const BondStrength& old_strength, [[maybe_unused]] const BondMemory& memory,
    [[maybe_unused]] const GidView& gid, [[maybe_unused]] int i, [[maybe_unused]] int j) {
  if constexpr (Law::kBonds) {
    if (carry_bonds) {
      hist.b.state(k) = old_bonds.state(k);
      if (hist.b.stores_strengths()) {
        hist.b.phi_n(k) = old_bonds.normal_strength(k, old_strength);
        hist.b.phi_s(k) = old_bonds.shear_strength(k, old_strength);
      }
    } else {
      restore_bond_state<Law>(hist, k, memory, gid, i, j);
    }
  }
}

// Fresh history for the pairs of `set` (the list of `from`), bond states carried over.
template <class Exec, class Law>
void adopt_contacts(const Exec& exec, const ContactSet<Law>& set, const ContactCarry& from,
                    const GidView& gid, const BondMemory& memory) {
  auto hist = set.history;
  auto overlap = set.results.overlap;
  auto old_overlap = from.overlap;
  auto old_bonds = from.bonds;
  const BondStrength old_strength = from.strength;
  auto first = set.pairs.first, second = set.pairs.second;
  const bool carry_bonds = Law::kBonds && old_bonds.state.extent(0) > 0;
  Kokkos::parallel_for(
      "adopt_contacts", Kokkos::RangePolicy<Exec>(exec, 0, from.pairs.count),
      KOKKOS_LAMBDA(const int k) {
        Law::reset(hist, k);
        overlap(k) = old_overlap(k);
        adopt_bond_state<Law>(hist, k, carry_bonds, old_bonds, old_strength, memory, gid, first(k),
                              second(k));
      });
  exec.fence();
}

// The stored shear force, bond state and engagement of the first n pairs of `set`.
template <class Exec, class Law>
void contact_records(const Exec& exec, const Law& law, const ContactSet<Law>& set, int n,
                     const Kokkos::View<Real* [3], Vec3Layout, MemSpace>& shear,
                     const IntView& bond, const IntView& engaged) {
  auto hist = set.history;
  auto ov = set.results.overlap;
  Kokkos::parallel_for(
      "contact_records", Kokkos::RangePolicy<Exec>(exec, 0, n), KOKKOS_LAMBDA(const int k) {
        store3(shear, k, Law::shear_force(hist, k));
        bond(k) = law.bond_state(hist, k);
        engaged(k) = law.engaged(hist, k, ov(k)) ? 1 : 0;
      });
  exec.fence();
}

// Bonds every touching pair of `set` that has never been bonded; returns how many.
template <class Exec, class Law>
int bond_touching(const Exec& exec, const ContactSet<Law>& set, const BondStrength& strength,
                  const ParticleViews& p, const Box& box) {
  int made = 0;
  auto hist = set.history;
  auto first = set.pairs.first, second = set.pairs.second;
  auto gid = p.gid;
  Kokkos::parallel_reduce(
      "bond_touching", Kokkos::RangePolicy<Exec>(exec, 0, set.pairs.count),
      KOKKOS_LAMBDA(const int k, int& acc) {
        // Overlap from the current positions: the stored one is that of the last force
        // computation (0 for a pair new to the list, e.g. in a fresh engine).
        const int i = first(k), j = second(k);
        const Real u = p.radius(i) + p.radius(j) - norm(box.delta(load3(p.x, i), load3(p.x, j)));
        if (u <= 0 || hist.b.state(k) != kUnbonded) return;
        make_bond(strength, hist.b, k, gid(first(k)), gid(second(k)));
        ++acc;
      },
      made);
  return made;
}

}  // namespace ball_contacts_detail

template <class Law>
BallContacts<Law>::BallContacts(const Law& law, Backend backend)
    : law_(law), backend_(backend), per_bond_strengths_(draws_bond_strengths(law)) {
  if constexpr (Law::kBonds) {
    log_.count = Kokkos::View<int, MemSpace>("break_count");
    size_log();
  }
}

template <class Law>
bool BallContacts<Law>::bonds_unbreakable() const {
  if constexpr (Law::kBonds) {
    // -Fn >= phi_n and |Fs| >= phi_s never hold for infinite strengths (composed_law.hpp).
    const BondStrength& s = law_.bonds.strength;
    return std::isinf(s.normal_mean) && s.normal_mean > 0 && std::isinf(s.shear_mean) &&
           s.shear_mean > 0;
  }
  return true;
}

// The log needs a slot for every bond that can break before the next drain: none when no
// bond can break, every pair of the list when contacts that form later bond too, else every
// bonded pair. It grows, keeping undrained events, and never shrinks.
template <class Law>
void BallContacts<Law>::size_log() {
  if constexpr (Law::kBonds) {
    log_unbreakable_ = bonds_unbreakable();
    log_new_contacts_ = law_.bonds.bond_new_contacts != 0;
    int breakable = 0;
    if (!log_unbreakable_) {
      if (law_.bonds.bond_new_contacts) {
        breakable = set_.pairs.count;
      } else if (set_.pairs.count > 0) {
        with_backend(backend_, [&](auto exec) {
          breakable =
              ball_contacts_detail::count_bonded(exec, set_.history.b.state, set_.pairs.count);
        });
      }
    }
    const int want = std::max(breakable, 64);
    if (static_cast<int>(log_.events.extent(0)) < want) {
      Kokkos::View<BreakEvent*, MemSpace> grown("break_events", want);
      int pending = 0;
      if (log_.events.extent(0) > 0) Kokkos::deep_copy(pending, log_.count);
      pending = std::min(pending, static_cast<int>(log_.events.extent(0)));
      if (pending > 0) {
        const auto kept = std::make_pair(0, pending);
        Kokkos::deep_copy(Kokkos::subview(grown, kept), Kokkos::subview(log_.events, kept));
      }
      log_.events = grown;
    }
    law_.bonds.log = log_;
  }
}

template <class Law>
int BallContacts<Law>::adopt(PairList pairs, ReverseIndex reverse, const ParticleViews& p,
                             const BondMemory& memory, bool keep_results) {
  int kept = 0;
  with_backend(backend_, [&](auto exec) {
    if constexpr (Law::kBonds) {
      // A bond persists however far its balls separate (SPEC 5.3): bonded pairs of the
      // current list that the new one lacks (beyond its cut-off) are added to it.
      const int old_count = set_.pairs.count;
      IntView missing("bonds_missing", old_count);
      auto first = set_.pairs.first, second = set_.pairs.second;
      kept = ball_contacts_detail::mark_missing_bonds(exec, set_, pairs, p, missing);
      if (kept > 0) {
        auto host = [](const auto& v) {
          return Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
        };
        auto h_missing = host(missing), h_first = host(first), h_second = host(second);
        auto old_gid = host(set_.gid);
        auto local_of = host(p.local_of);
        std::vector<std::pair<int, int>> extra;  // local indices of `p`
        for (int k = 0; k < old_count; ++k)
          if (h_missing(k))
            extra.emplace_back(local_of(old_gid(h_first(k))), local_of(old_gid(h_second(k))));
        pairs = add_pairs(pairs, p.n, std::move(extra));
        reverse = build_reverse_index(exec, p.stored(), pairs);
      }
    }
    // One contact set is held between rebuilds. The old one's forces are not carried, so
    // they are released before the new set is allocated: the peak of a rebuild holds the
    // old history and overlaps beside the new set, not two whole sets.
    ContactSet<Law> fresh;
    fresh.pairs = pairs;
    fresh.reverse = reverse;
    fresh.gid = p.gid;
    fresh.local_of = p.local_of;
    if (!keep_results) {
      set_.results.force = Vec3View{};
      set_.results.torque = Vec3View{};
    }
    fresh.reserve(pairs.count, per_bond_strengths_);
    carry_history(exec, set_, fresh, p, memory);
    set_ = std::move(fresh);
  });
  size_log();
  return kept;
}

template <class Law>
ContactCarry BallContacts<Law>::carry() const {
  ContactCarry c{set_.pairs, set_.reverse, set_.results.overlap, {}, {}};
  if constexpr (Law::kBonds) {
    c.bonds = set_.history.b;
    c.strength = law_.bonds.strength;
  }
  return c;
}

template <class Law>
void BallContacts<Law>::adopt_from(const ContactCarry& from, const ParticleViews& p,
                                   const BondMemory& memory) {
  if constexpr (Law::kBonds) {
    // Carried bonds keep their strengths: per pair, unless both laws fix the same ones.
    const BondStrength& mine = law_.bonds.strength;
    const bool same_fixed = !from.bonds.stores_strengths() &&
                            from.strength.normal_mean == mine.normal_mean &&
                            from.strength.shear_mean == mine.shear_mean;
    const bool carried = from.bonds.state.extent(0) > 0;
    per_bond_strengths_ = draws_bond_strengths(law_) || (carried && !same_fixed);
  }
  set_ = ContactSet<Law>{};
  set_.pairs = from.pairs;
  set_.reverse = from.reverse;
  set_.gid = p.gid;
  set_.local_of = p.local_of;
  set_.reserve(from.pairs.count, per_bond_strengths_);
  with_backend(backend_, [&](auto exec) {
    ball_contacts_detail::adopt_contacts(exec, set_, from, p.gid, memory);
  });
  size_log();
}

template <class Law>
void BallContacts<Law>::compute_forces(const ParticleViews& p, const Box& box, double dt,
                                       double time) {
  law_.prepare(static_cast<Real>(dt));
  if constexpr (Law::kBonds) {
    law_.bonds.time = time;
    // Strengths or bond_new_contacts changed through law() since the log was sized.
    if ((log_unbreakable_ && !bonds_unbreakable()) ||
        (!log_new_contacts_ && law_.bonds.bond_new_contacts))
      size_log();
  }
  with_backend(backend_, [&](auto exec) {
    compute_pair_forces(exec, law_, p, set_, box, static_cast<Real>(dt));
  });
}

template <class Law>
CriticalStep BallContacts<Law>::critical_timestep(const ParticleViews& p, const Box& box,
                                                  const WallSet& walls,
                                                  const WallLaws<WallLaw>& wall_laws,
                                                  bool conservative, const WallReach& reach) {
  CriticalStep out;
  // The law's choice outside the generic lambda: nvcc 13 instantiates the discarded branch
  // of an `if constexpr` inside one (then the Burgers laws have no shear_modulus).
  if constexpr (requires { Law::kRayleighTimestep; }) {
    with_backend(backend_, [&](auto exec) {
      out = rayleigh_timestep(exec, p, law_.shear_modulus, law_.poisson);
    });
  } else {
    with_backend(backend_, [&](auto exec) {
      out =
          ::dem::critical_timestep(exec, p, set_, law_, box, walls, wall_laws, conservative, reach);
    });
  }
  return out;
}

template <class Law>
PairSums BallContacts<Law>::sums() {
  PairSums s;
  with_backend(backend_, [&](auto exec) { s = pair_sums(exec, law_, set_); });
  return s;
}

template <class Law>
PairOverlapPeak BallContacts<Law>::overlap_peak(const ParticleViews& p) const {
  PairOverlapPeak out;
  with_backend(backend_, [&](auto exec) {
    const OverlapPeak peak = pair_overlap_peak(exec, p, set_);
    out.ratio = peak.ratio;
    if (peak.index < 0) return;
    auto one = [&](const IntView& v) {
      auto h =
          Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), Kokkos::subview(v, peak.index));
      return h();
    };
    out.i = one(set_.pairs.first);
    out.j = one(set_.pairs.second);
  });
  return out;
}

template <class Law>
std::vector<ContactRecord> BallContacts<Law>::records(const ParticleViews& p) const {
  std::vector<ContactRecord> out;
  const int count = set_.pairs.count;
  if (count == 0) return out;
  auto host = [](const auto& v) {
    return Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
  };
  auto first = host(set_.pairs.first);
  auto second = host(set_.pairs.second);
  auto force = host(set_.results.force);
  auto overlap = host(set_.results.overlap);
  auto gid = host(p.gid);
  // The stored shear force and bond state through the law on a host copy of the history.
  const int n = count;
  Kokkos::View<Real* [3], Kokkos::HostSpace> shear("shear_host", n);
  Kokkos::View<int*, Kokkos::HostSpace> bond("bond_host", n);
  Kokkos::View<int*, Kokkos::HostSpace> engaged("engaged_host", n);
  {
    Kokkos::View<Real* [3], Vec3Layout, MemSpace> shear_d("shear_d", n);
    IntView bond_d("bond_d", n), engaged_d("engaged_d", n);
    with_backend(backend_, [&](auto exec) {
      ball_contacts_detail::contact_records(exec, law_, set_, n, shear_d, bond_d, engaged_d);
    });
    Kokkos::deep_copy(shear, shear_d);
    Kokkos::deep_copy(bond, bond_d);
    Kokkos::deep_copy(engaged, engaged_d);
  }
  for (int k = 0; k < count; ++k) {
    if (!engaged(k)) continue;
    out.push_back({first(k),
                   second(k),
                   {force(k, 0), force(k, 1), force(k, 2)},
                   {shear(k, 0), shear(k, 1), shear(k, 2)},
                   overlap(k),
                   bond(k),
                   gid(first(k)),
                   gid(second(k)),
                   k});
  }
  return out;
}

template <class Law>
int BallContacts<Law>::bond_touching(const ParticleViews& p, const Box& box) {
  int made = 0;
  if constexpr (Law::kBonds) {
    with_backend(backend_, [&](auto exec) {
      made = ball_contacts_detail::bond_touching(exec, set_, law_.bonds.strength, p, box);
    });
    size_log();
  }
  return made;
}

template <class Law>
void BallContacts<Law>::set_bond_state(const std::vector<int>& pairs, int state,
                                       const ParticleViews& p) {
  if constexpr (Law::kBonds) {
    const BondHistory& b = set_.history.b;
    auto hs = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), b.state);
    auto hn = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), b.phi_n);
    auto hp = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), b.phi_s);
    auto first = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), set_.pairs.first);
    auto second = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), set_.pairs.second);
    auto gid = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.gid);
    for (int k : pairs) {
      hs(k) = state;
      if (state == kBonded && b.stores_strengths()) {
        const BondStrengthPair drawn =
            draw_bond_strengths(law_.bonds.strength, gid(first(k)), gid(second(k)));
        hn(k) = drawn.normal;
        hp(k) = drawn.shear;
      }
    }
    Kokkos::deep_copy(b.state, hs);
    if (b.stores_strengths()) {
      Kokkos::deep_copy(b.phi_n, hn);
      Kokkos::deep_copy(b.phi_s, hp);
    }
    size_log();
  }
}

template <class Law>
std::vector<BreakEvent> BallContacts<Law>::drain_breaks() {
  std::vector<BreakEvent> out;
  if constexpr (Law::kBonds) {
    int count = 0;
    Kokkos::deep_copy(count, log_.count);
    if (count == 0) return out;
    if (count > static_cast<int>(log_.events.extent(0)))
      throw std::logic_error("break log overflow: " + std::to_string(count) + " breaks for " +
                             std::to_string(log_.events.extent(0)) + " slots");
    auto events = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), log_.events);
    out.assign(events.data(), events.data() + count);
    std::sort(out.begin(), out.end(), [](const BreakEvent& a, const BreakEvent& b) {
      return std::tie(a.time, a.gi, a.gj) < std::tie(b.time, b.gi, b.gj);
    });
    Kokkos::deep_copy(log_.count, 0);
  }
  return out;
}

template <class Law>
ContactArrays BallContacts<Law>::save() const {
  using engine_detail::to_named;
  ContactArrays a;
  const int count = set_.pairs.count;
  auto to_vector = [](const IntView& v, int size) {
    auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
    std::vector<std::int64_t> out(size);
    for (int k = 0; k < size; ++k) out[k] = h(k);
    return out;
  };
  if (count > 0 || set_.pairs.offset.extent(0) > 0) {
    a.offset = to_vector(set_.pairs.offset, static_cast<int>(set_.pairs.offset.extent(0)));
    a.first = to_vector(set_.pairs.first, count);
    a.second = to_vector(set_.pairs.second, count);
    a.overlap = to_named("overlap", set_.results.overlap, count).real;
    // The last step's results, so that measurements of the restored state agree too.
    a.history.push_back(to_named("result/force", set_.results.force, count));
    a.history.push_back(to_named("result/torque", set_.results.torque, count));
    set_.history.each([&](const char* name, const auto& view) {
      a.history.push_back(to_named(name, view, count));
    });
  }
  return a;
}

template <class Law>
void BallContacts<Law>::restore(const ContactArrays& a, const ParticleViews& p) {
  const int n = p.n;
  const int count = static_cast<int>(a.first.size());
  if (a.second.size() != a.first.size() || a.overlap.size() != a.first.size() ||
      (a.offset.size() != static_cast<std::size_t>(n) + 1 && !(a.offset.empty() && count == 0)))
    throw std::runtime_error("checkpoint: the contact pair list does not fit " + std::to_string(n) +
                             " balls");
  auto to_view = [](const std::vector<std::int64_t>& v, const std::string& label) {
    IntView out(label, v.size());
    auto h = Kokkos::create_mirror_view(out);
    for (std::size_t k = 0; k < v.size(); ++k) h(k) = static_cast<int>(v[k]);
    Kokkos::deep_copy(out, h);
    return out;
  };
  PairList pairs;
  pairs.count = count;
  pairs.offset =
      a.offset.empty() ? IntView("pair_offset", n + 1) : to_view(a.offset, "pair_offset");
  pairs.first = to_view(a.first, "pair_first");
  pairs.second = to_view(a.second, "pair_second");
  // A checkpoint that holds bond strengths (drawn per bond, or carried from another law)
  // restores them; one that holds none had this law's fixed ones.
  if constexpr (Law::kBonds)
    per_bond_strengths_ = draws_bond_strengths(law_) || a.find("bond_phi_n") != nullptr;
  set_ = ContactSet<Law>{};
  set_.reserve(count, per_bond_strengths_);
  set_.pairs = pairs;
  set_.gid = p.gid;
  set_.local_of = p.local_of;
  with_backend(backend_,
               [&](auto exec) { set_.reverse = build_reverse_index(exec, p.stored(), pairs); });
  NamedArray overlap{"overlap", 1, false, a.overlap, {}};
  engine_detail::from_named(overlap, set_.results.overlap, count);
  const std::pair<const char*, Vec3View> results[] = {{"result/force", set_.results.force},
                                                      {"result/torque", set_.results.torque}};
  for (const auto& [name, view] : results)
    if (const NamedArray* saved = a.find(name)) engine_detail::from_named(*saved, view, count);
  set_.history.each([&](const char* name, const auto& view) {
    const NamedArray* saved = a.find(name);
    if (!saved)
      throw std::runtime_error(std::string("checkpoint: contact history '") + name +
                               "' is missing (a checkpoint of another contact law?)");
    engine_detail::from_named(*saved, view, count);
  });
  size_log();
}

}  // namespace dem
