// Binning and Verlet pairs against a brute-force search, open and periodic boxes; history
// carry-over by pair matching.
#include <gtest/gtest.h>

#include <set>

#include "kernels/contact/linear.hpp"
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

TEST(ContactSet, HistoryCarriedOverByPairMatchingAndCapacityGrows) {
  using Set = ContactSet<LinearLaw>;
  auto make = [](std::vector<std::pair<int, int>> pairs, int n) {
    Set s;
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
    s.reserve(s.pairs.count);
    return s;
  };
  Set old_set = make({{0, 1}, {0, 3}, {1, 2}, {2, 3}}, 4);
  for (int k = 0; k < 4; ++k) old_set.history.shear(k, 1) = 10.0 + k;
  Set fresh = make({{0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}}, 4);
  const int cap = fresh.capacity;
  carry_history(Kokkos::DefaultExecutionSpace(), old_set, fresh);
  EXPECT_EQ(fresh.history.shear(0, 1), 0.0);   // (0,2) new
  EXPECT_EQ(fresh.history.shear(1, 1), 11.0);  // (0,3)
  EXPECT_EQ(fresh.history.shear(2, 1), 12.0);  // (1,2)
  EXPECT_EQ(fresh.history.shear(3, 1), 0.0);   // (1,3) new
  EXPECT_EQ(fresh.history.shear(4, 1), 13.0);  // (2,3)
  fresh.reserve(cap + 1);
  EXPECT_GT(fresh.capacity, cap);
}

}  // namespace
}  // namespace dem
