// Global ids are separate from local indices, and contact history is keyed by them
// (kernels/contact_set.hpp, issue 35): a loaded pack whose balls are put in another local
// order (Engine::reorder_balls, the step a spatial sort or a migration takes) keeps every
// contact's state bit for bit, computes the same pair forces in the next step, and goes on as
// the engine not reordered, to the rounding of its per-ball sums.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <numeric>
#include <utility>
#include <vector>

#include "engine/engine.hpp"
#include "pack/random_pack.hpp"
#include "pack/rng.hpp"
#include "protocol/pack_stage.hpp"
#include "protocol/scene_setup.hpp"
#include "protocol/timestep_choice.hpp"
#include "scene/load_scene.hpp"
#include "support/periodic_pack.hpp"

namespace dem {
namespace {

using IdPair = std::pair<GlobalId, GlobalId>;

// Every touching or bonded contact, by the global ids of its balls.
std::map<IdPair, ContactRecord> contacts_by_ids(const Engine& e) {
  std::map<IdPair, ContactRecord> out;
  for (const ContactRecord& r : e.contacts()) out[{std::min(r.gi, r.gj), std::max(r.gi, r.gj)}] = r;
  return out;
}

bool same_bits(const ContactRecord& a, const ContactRecord& b) {
  return std::memcmp(a.force.data(), b.force.data(), sizeof a.force) == 0 &&
         std::memcmp(a.shear.data(), b.shear.data(), sizeof a.shear) == 0 &&
         std::memcmp(&a.overlap, &b.overlap, sizeof a.overlap) == 0 && a.bond == b.bond;
}

// How many contacts of `a` are missing from `b` or differ in a bit; `b` must have no others.
int contact_differences(const Engine& a, const Engine& b) {
  const auto ca = contacts_by_ids(a), cb = contacts_by_ids(b);
  int differ =
      static_cast<int>(ca.size() > cb.size() ? ca.size() - cb.size() : cb.size() - ca.size());
  for (const auto& [ids, r] : ca) {
    const auto it = cb.find(ids);
    differ += it == cb.end() || !same_bits(r, it->second);
  }
  return differ;
}

std::vector<int> shuffled(int n, std::uint64_t seed) {
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  Rng rng(seed);
  for (std::size_t i = order.size() - 1; i > 0; --i)
    std::swap(order[i], order[static_cast<std::size_t>(rng.uniform(0.0, i + 1.0))]);
  return order;
}

// Position of each global id.
std::map<GlobalId, Vec3> positions_by_ids(const Engine& e) {
  std::map<GlobalId, Vec3> out;
  const auto ids = e.global_ids();
  const auto x = e.positions();
  for (std::size_t k = 0; k < ids.size(); ++k) out[ids[k]] = x[k];
  return out;
}

// `a` and `b` are the same engine state; `b` is reordered, `a` rebuilds its list at the same
// step (the reordering rebuilds), then both run `steps` more.
void expect_reorder_keeps_contacts(Engine& a, Engine& b, std::int64_t steps) {
  ASSERT_GT(a.contacts().size(), 100u);
  const std::vector<int> order = shuffled(b.ball_count(), 17);
  b.reorder_balls(order);
  // The ids went with their balls.
  const auto ids = b.global_ids();
  const auto xa = a.positions(), xb = b.positions();
  for (int k = 0; k < b.ball_count(); ++k) {
    ASSERT_EQ(ids[k], order[k]);
    ASSERT_EQ(std::memcmp(xb[k].data(), xa[order[k]].data(), sizeof(Vec3)), 0);
  }
  EXPECT_EQ(contact_differences(a, b), 0) << "contact state after the reordering";
  a.force_rebuild();
  a.cycle(1);
  b.cycle(1);
  EXPECT_EQ(contact_differences(a, b), 0) << "pair forces of the step after the reordering";
  a.cycle(steps);
  b.cycle(steps);
  const auto pa = positions_by_ids(a), pb = positions_by_ids(b);
  double worst = 0;
  for (const auto& [id, x] : pa)
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(x[c] - pb.at(id)[c]));
  EXPECT_LT(worst, 1e-9 * a.max_radius()) << "positions " << steps << " steps on";
  EXPECT_EQ(a.measure().contacts, b.measure().contacts);
  EXPECT_EQ(a.measure().bonds, b.measure().bonds);
  EXPECT_EQ(a.breaks().size(), b.breaks().size());
}

// A frictional, damped linear pack, compressed along z so that contacts carry shear history
// (some slide at the Coulomb limit).
TEST(Reorder, FrictionalPackKeepsEveryContactBitForBit) {
  Scene s = test::damped_periodic_scene();
  Engine a(engine_settings(s, default_backend()), random_pack(pack_request(s)), {});
  grow_and_settle(a, s);
  a.set_friction(s.material.friction);
  a.set_strain_rate({0.5, 0.5, -1.0});
  a.cycle(300);
  // The same state in a second engine (Engine copies share their views).
  Engine b(engine_settings(s, default_backend()), random_pack(pack_request(s)), {});
  b.set_strain_rate({0.5, 0.5, -1.0});
  b.restore(a.checkpoint());
  expect_reorder_keeps_contacts(a, b, 200);
}

// The bonded Burgers smoke specimen under its unloading: bond states, drawn strengths, the
// Burgers elements' history and breaks all keyed by global ids.
TEST(Reorder, BondedBurgersSpecimenKeepsEveryContactAndBondBitForBit) {
  const Scene s =
      load_scene_file(std::string(DEM_CONFIGS_DIR) + "/smoke/burgers_bonded_small.toml");
  Engine a(engine_settings(s, default_backend()), random_pack(pack_request(s)), scene_walls(s));
  grow_and_settle(a, s);
  a.set_ball_law(scene_ball_law(s));
  ASSERT_GT(a.bond_contacts(), 100);
  choose_timestep(a, s.timestep, false);
  for (std::size_t w = 0; w < s.walls.size(); ++w) a.walls()[w].velocity = s.walls[w].velocity;
  a.cycle(300);
  Engine b(engine_settings(s, default_backend()), random_pack(pack_request(s)), scene_walls(s));
  b.set_ball_law(scene_ball_law(s));
  b.restore(a.checkpoint());
  expect_reorder_keeps_contacts(a, b, 300);
  EXPECT_GT(a.breaks().size(), 0u) << "the comparison should include broken bonds";
}

// A reordering that is not a permutation is refused, naming the entry.
TEST(Reorder, AnOrderThatIsNotAPermutationIsRefused) {
  Scene s;
  s.material.radius = 1e-3;
  s.pack.count = 20;
  s.domain.periodic = {true, true, true};
  s.domain.lo = {0, 0, 0};
  s.domain.hi = {10e-3, 10e-3, 10e-3};
  s.pack.region = "box";
  Engine e(engine_settings(s, default_backend()), random_pack(pack_request(s)), {});
  std::vector<int> order(e.ball_count(), 0);
  EXPECT_THROW(e.reorder_balls(order), std::invalid_argument);
  EXPECT_THROW(e.reorder_balls({1, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace dem
