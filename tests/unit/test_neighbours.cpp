// Binning and Verlet pairs against a brute-force search, open and periodic boxes; history
// carry-over by pair matching; the bytes a contact set holds; the moments each ball's gather
// forms from the stored n x F.
#include <gtest/gtest.h>

#include <set>

#include "kernels/contact/linear.hpp"
#include "kernels/contact/pair_forces.hpp"
#include "kernels/contact_set.hpp"
#include "pack/rng.hpp"

namespace dem {
namespace {

ParticleViews random_balls(int n, double edge, std::uint64_t seed) {
  ParticleViews p;
  p.allocate(n);
  Rng rng(seed);
  for (int i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) p.x(i, a) = rng.uniform(0.0, edge);
    p.radius(i) = rng.uniform(0.4e-3, 0.6e-3);
  }
  return p;
}

std::set<std::pair<int, int>> brute_force(const ParticleViews& p, const Box& box, double skin) {
  std::set<std::pair<int, int>> out;
  for (int i = 0; i < p.n; ++i)
    for (int j = i + 1; j < p.n; ++j) {
      const V3 d = box.delta(load3(p.x, i), load3(p.x, j));
      const double cut = p.radius(i) + p.radius(j) + skin;
      if (norm2(d) < cut * cut) out.insert({i, j});
    }
  return out;
}

CellGrid grid_for(const Box& box, double edge, double cut) {
  CellGrid g;
  for (int a = 0; a < 3; ++a) {
    g.periodic[a] = box.periodic[a];
    g.lo[a] = 0;
    g.n[a] = std::max(1, static_cast<int>(edge / cut));
    g.cell[a] = box.periodic[a] ? edge / g.n[a] : cut;
    if (!box.periodic[a]) g.n[a] += 1;
  }
  return g;
}

void check_pairs(bool periodic) {
  const double edge = 8e-3, skin = 1e-4, cut = 2 * 0.6e-3 + skin;
  ParticleViews p = random_balls(600, edge, periodic ? 3 : 4);
  Box box;
  for (int a = 0; a < 3; ++a) {
    box.periodic[a] = periodic;
    box.len[a] = edge;
  }
  const CellGrid g = grid_for(box, edge, cut);
  Kokkos::DefaultExecutionSpace exec;
  const Bins bins = bin_particles(exec, p, g);
  const PairList list = build_pair_list(exec, p, box, g, bins, skin);
  const auto expected = brute_force(p, box, skin);
  ASSERT_EQ(static_cast<std::size_t>(list.count), expected.size());
  std::pair<int, int> previous{-1, -1};
  for (int k = 0; k < list.count; ++k) {
    const std::pair<int, int> pr{list.first(k), list.second(k)};
    EXPECT_TRUE(expected.count(pr)) << pr.first << "," << pr.second;
    EXPECT_LT(previous, pr) << "pairs must be sorted by (i, j)";
    previous = pr;
  }
  for (int i = 0; i < p.n; ++i)
    for (int k = list.offset(i); k < list.offset(i + 1); ++k) EXPECT_EQ(list.first(k), i);
  // Reverse index: every pair appears once under its second ball, in ascending order.
  const ReverseIndex rev = build_reverse_index(exec, p.n, list);
  int total = 0;
  for (int j = 0; j < p.n; ++j)
    for (int q = rev.offset(j); q < rev.offset(j + 1); ++q, ++total) {
      EXPECT_EQ(list.second(rev.pairs(q)), j);
      if (q > rev.offset(j)) EXPECT_LT(rev.pairs(q - 1), rev.pairs(q));
    }
  EXPECT_EQ(total, list.count);
}

// Ghost balls (kernels/particles.hpp, the communication seam): binned, and partners of local
// balls in the pair list, never rows of it; the reverse index holds their pairs too. The
// same balls all local give the reference pairs.
TEST(Neighbours, GhostsArePartnersOfLocalBallsOnly) {
  const double edge = 8e-3, skin = 1e-4, cut = 2 * 0.6e-3 + skin;
  const int local = 400, ghosts = 200;
  const ParticleViews all = random_balls(local + ghosts, edge, 7);
  ParticleViews p;
  p.allocate(local, ghosts);
  ASSERT_EQ(p.stored(), local + ghosts);
  for (int i = 0; i < p.stored(); ++i) {
    for (int a = 0; a < 3; ++a) p.x(i, a) = all.x(i, a);
    p.radius(i) = all.radius(i);
  }
  Box box;
  for (int a = 0; a < 3; ++a) box.len[a] = edge;
  const CellGrid g = grid_for(box, edge, cut);
  Kokkos::DefaultExecutionSpace exec;
  const PairList list = build_pair_list(exec, p, box, g, bin_particles(exec, p, g), skin);
  std::set<std::pair<int, int>> expected;  // global ids are the storage order here
  for (const auto& pr : brute_force(all, box, skin))
    if (pr.first < local) expected.insert(pr);
  int with_ghost = 0;
  for (const auto& pr : expected) with_ghost += pr.second >= local;
  ASSERT_GT(with_ghost, 0) << "the test needs local-ghost pairs";
  ASSERT_EQ(list.offset.extent(0), static_cast<std::size_t>(local) + 1);
  ASSERT_EQ(static_cast<std::size_t>(list.count), expected.size());
  for (int k = 0; k < list.count; ++k)
    EXPECT_TRUE(expected.count({list.first(k), list.second(k)}))
        << list.first(k) << "," << list.second(k);
  const ReverseIndex rev = build_reverse_index(exec, p.stored(), list);
  int total = 0;
  for (int j = 0; j < p.stored(); ++j)
    for (int q = rev.offset(j); q < rev.offset(j + 1); ++q, ++total)
      EXPECT_EQ(list.second(rev.pairs(q)), j);
  EXPECT_EQ(total, list.count);
}

TEST(Neighbours, OpenBoxMatchesBruteForce) { check_pairs(false); }
TEST(Neighbours, PeriodicBoxMatchesBruteForce) { check_pairs(true); }

TEST(Neighbours, BinsKeepBallOrderInsideACell) {
  ParticleViews p = random_balls(2000, 5e-3, 9);
  Box box;
  const CellGrid g = grid_for(box, 5e-3, 1.3e-3);
  const Bins b = bin_particles(Kokkos::DefaultExecutionSpace(), p, g);
  for (int c = 0; c < g.count(); ++c)
    for (int k = b.offset(c) + 1; k < b.offset(c + 1); ++k) EXPECT_LT(b.balls(k - 1), b.balls(k));
  EXPECT_EQ(b.offset(g.count()), 2000);
}

using LinearSet = ContactSet<LinearLaw>;

// A contact set of `pairs` (local indices, sorted by first ball) for the balls `p`.
LinearSet contact_set(const std::vector<std::pair<int, int>>& pairs, const ParticleViews& p) {
  LinearSet s;
  const int n = p.n;
  s.pairs.count = static_cast<int>(pairs.size());
  s.pairs.offset = IntView("o", n + 1);
  s.pairs.first = IntView("f", pairs.size());
  s.pairs.second = IntView("s", pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    s.pairs.first(k) = pairs[k].first;
    s.pairs.second(k) = pairs[k].second;
    s.pairs.offset(pairs[k].first + 1) = static_cast<int>(k + 1);
  }
  for (int i = 1; i <= n; ++i)
    s.pairs.offset(i) = std::max(s.pairs.offset(i), s.pairs.offset(i - 1));
  s.gid = p.gid;
  s.local_of = p.local_of;
  s.reserve(s.pairs.count);
  return s;
}

TEST(ContactSet, HistoryCarriedOverByPairMatchingAndCapacityGrows) {
  ParticleViews p;
  p.allocate(4);  // global ids 0..3 in local order
  LinearSet old_set = contact_set({{0, 1}, {0, 3}, {1, 2}, {2, 3}}, p);
  for (int k = 0; k < 4; ++k) old_set.history.shear(k, 1) = 10.0 + k;
  LinearSet fresh = contact_set({{0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}}, p);
  const int cap = fresh.capacity;
  carry_history(Kokkos::DefaultExecutionSpace(), old_set, fresh, p);
  EXPECT_EQ(fresh.history.shear(0, 1), 0.0);   // (0,2) new
  EXPECT_EQ(fresh.history.shear(1, 1), 11.0);  // (0,3)
  EXPECT_EQ(fresh.history.shear(2, 1), 12.0);  // (1,2)
  EXPECT_EQ(fresh.history.shear(3, 1), 0.0);   // (1,3) new
  EXPECT_EQ(fresh.history.shear(4, 1), 13.0);  // (2,3)
  fresh.reserve(cap + 1);
  EXPECT_GT(fresh.capacity, cap);
}

// The balls reordered between the two lists: history is found by the balls' global ids, and
// each pair is held by its smaller id in both (so its stored vectors keep their sign).
TEST(ContactSet, HistoryFollowsGlobalIdsWhenTheBallsAreReordered) {
  ParticleViews before;
  before.allocate(4);
  LinearSet old_set = contact_set({{0, 1}, {0, 3}, {1, 2}, {2, 3}}, before);
  for (int k = 0; k < 4; ++k) old_set.history.shear(k, 1) = 10.0 + k;
  ParticleViews after;
  after.allocate(4);
  const GlobalId ids[4] = {2, 0, 3, 1};  // local k holds global id ids[k]
  after.gid = GidView("gid", 4);
  for (int k = 0; k < 4; ++k) after.gid(k) = ids[k];
  after.local_of = map_global_ids(after.gid);
  // Pairs by global ids {2,3}, {0,2} (new), {0,3}, {1,2}, in the new local indices.
  LinearSet fresh = contact_set({{0, 2}, {1, 0}, {1, 2}, {3, 0}}, after);
  carry_history(Kokkos::DefaultExecutionSpace(), old_set, fresh, after);
  EXPECT_EQ(fresh.history.shear(0, 1), 13.0);  // {2,3}
  EXPECT_EQ(fresh.history.shear(1, 1), 0.0);   // {0,2} new
  EXPECT_EQ(fresh.history.shear(2, 1), 11.0);  // {0,3}
  EXPECT_EQ(fresh.history.shear(3, 1), 12.0);  // {1,2}
  // An id map refuses repeated ids.
  after.gid(3) = 2;
  EXPECT_THROW(map_global_ids(after.gid), std::invalid_argument);
}

TEST(ContactSet, BytesCountThePairListResultsAndHistory) {
  ContactSet<LinearLaw> s;
  const int n = 7, count = 5;
  s.pairs = {count, IntView("o", n + 1), IntView("f", count), IntView("s", count)};
  s.reverse = {IntView("ro", n + 1), IntView("rp", count)};
  s.reserve(count);
  EXPECT_EQ(s.capacity, count);  // sized exactly: every rebuild allocates a fresh set
  // Pair list and reverse index: 2 (n + 1) + 3 count ints; per pair: force, n x F, overlap
  // and the linear shear force (3 + 3 + 1 + 3 reals).
  const std::size_t ints = 2 * (n + 1) + 3 * count, reals = 10 * count;
  EXPECT_EQ(s.bytes(), ints * sizeof(int) + reals * sizeof(Real));
}

// Two balls of different radii touching with a sliding velocity: the moments the gather
// forms from n x F are (x_c - x_i) x (-F) on the first ball and (x_c - x_j) x F on the
// second, with the contact point x_c = x_i + (R_i - U/2) n.
TEST(ContactSet, GatherFormsEachBallsMomentAboutTheContactPoint) {
  ParticleViews p;
  p.allocate(2);
  const double ri = 1.0e-3, rj = 0.6e-3, u = 0.05e-3;
  const V3 n = (1.0 / std::sqrt(1.0 + 0.09 + 0.04)) * V3{1.0, 0.3, -0.2};
  const V3 xi{2e-3, 2e-3, 2e-3}, xj = xi + (ri + rj - u) * n;
  store3(p.x, 0, xi), store3(p.x, 1, xj);
  p.radius(0) = ri, p.radius(1) = rj;
  p.mass(0) = p.mass(1) = 1e-5;
  p.v(1, 2) = 0.2, p.w(0, 0) = 3.0;  // a shear force on top of the normal one
  ContactSet<LinearLaw> s;
  s.pairs = {1, IntView("o", 3), IntView("f", 1), IntView("s", 1)};
  s.pairs.first(0) = 0, s.pairs.second(0) = 1;
  s.pairs.offset(1) = s.pairs.offset(2) = 1;
  s.reserve(1);
  Kokkos::DefaultExecutionSpace exec;
  s.reverse = build_reverse_index(exec, 2, s.pairs);
  LinearLaw law;
  law.kn = 1e6, law.ks = 0.5e6, law.mu = 10;
  compute_pair_forces(exec, law, p, s, Box{}, 1e-5);
  exec.fence();
  const V3 f = load3(s.results.force, 0);
  ASSERT_GT(norm(f - dot(f, n) * n), 1e-3 * norm(f));  // the shear part is there
  const PairData data{s.pairs, s.reverse, s.results};
  const V3 xc = xi + (ri - 0.5 * u) * n;
  const V3 want_i = cross(xc - xi, -f), want_j = cross(xc - xj, f);
  const BallPairSum on_i = sum_pair_results(data, 0, ri), on_j = sum_pair_results(data, 1, rj);
  EXPECT_LT(norm(on_i.m - want_i), 1e-9 * norm(want_i));
  EXPECT_LT(norm(on_j.m - want_j), 1e-9 * norm(want_j));
  EXPECT_GT(norm(want_i - want_j), 0.2 * norm(want_i));  // the two arms differ
  EXPECT_EQ(norm(on_i.f + f), 0.0);
  EXPECT_EQ(norm(on_j.f - f), 0.0);
}

}  // namespace
}  // namespace dem
