// Engine::reorder_balls: a new local order of the balls (the step a spatial sort or a
// migration between processes takes). Every per-ball array is gathered into new views, so the
// contact set still holds the old order's global ids and map; the neighbour rebuild that
// follows finds each contact's history (and the last step's pair forces) by global ids
// (kernels/contact_set.hpp, carry_history).
#include <stdexcept>
#include <string>

#include "engine/engine.hpp"
#include "engine/host_views.hpp"

namespace dem {

namespace {

// out(k, ...) = in(order[k], ...) in a new view of the same label.
template <class View>
View gathered(const View& in, const std::vector<int>& order) {
  if (in.extent(0) == 0) return in;
  View out(in.label(), in.extent(0));
  auto from = engine_detail::host_copy(in);
  auto to = Kokkos::create_mirror_view(out);
  for (std::size_t k = 0; k < order.size(); ++k) {
    if constexpr (View::rank == 2)
      for (std::size_t c = 0; c < in.extent(1); ++c) to(k, c) = from(order[k], c);
    else
      to(k) = from(order[k]);
  }
  Kokkos::deep_copy(out, to);
  return out;
}

}  // namespace

void Engine::reorder_balls(const std::vector<int>& order) {
  const int n = particles_.n;
  if (order.size() != static_cast<std::size_t>(n))
    throw std::invalid_argument("reorder_balls: " + std::to_string(order.size()) + " indices for " +
                                std::to_string(n) + " balls");
  std::vector<int> new_index(n, -1);  // old local index -> new
  for (int k = 0; k < n; ++k) {
    const int old = order[k];
    if (old < 0 || old >= n || new_index[old] >= 0)
      throw std::invalid_argument("reorder_balls: order is not a permutation of 0.." +
                                  std::to_string(n - 1) + " (entry " + std::to_string(k) + " = " +
                                  std::to_string(old) + ")");
    new_index[old] = k;
  }
  // The contact set must describe the balls as they are now before they move.
  if (rebuild_pending_) with_backend(settings_.backend, [&](auto exec) { rebuild(exec, true); });
  particles_.each_ball_array([&](auto& view) { view = gathered(view, order); });
  particles_.local_of = map_global_ids(particles_.gid);
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    wall_state_.history[w].shear = gathered(wall_state_.history[w].shear, order);
    wall_state_.force[w] = gathered(wall_state_.force[w], order);
  }
  if (!member_mass_share_.empty()) {
    std::vector<double> share(n);
    for (int k = 0; k < n; ++k) share[k] = member_mass_share_[order[k]];
    member_mass_share_ = std::move(share);
  }
  if (clumps_.n > 0) {
    // Members are held by local index.
    auto member = engine_detail::host_copy(clumps_.member);
    for (std::size_t q = 0; q < member.extent(0); ++q) member(q) = new_index[member(q)];
    clumps_.member = IntView("clump_member", member.extent(0));
    Kokkos::deep_copy(clumps_.member, member);
  }
  rebuild_between_steps();
}

std::vector<GlobalId> Engine::global_ids() const {
  auto h = engine_detail::host_copy(particles_.gid);
  return std::vector<GlobalId>(h.data(), h.data() + particles_.n);
}

}  // namespace dem
