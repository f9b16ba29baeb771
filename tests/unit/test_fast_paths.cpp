// The CPU fast paths must give bit-identical results to the generic kernels:
// - the linear pair kernel (kernels/contact/linear_avx512.hpp) against PairKernel<LinearLaw>
//   run pair by pair, on a dense pack with stored shear forces (some pairs slip);
// - the per-ball step (kernels/integrate_avx512.hpp, used when a scene has no clumps) with
//   walls, against the generic kernel.
// On a build without the fast paths both sides take the generic code and the tests still
// check that the generic kernels agree with themselves; FastPaths.AreCompiledWhereTheCpuHas
// Avx512 fails such a build on a CPU that has AVX-512.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <numeric>
#include <string>

#include "kernels/binning.hpp"
#include "kernels/contact/pair_forces.hpp"
#include "kernels/integrate.hpp"
#include "kernels/simd_avx512.hpp"
#include "pack/rng.hpp"
#include "protocol/pack_stage.hpp"
#include "protocol/scene_setup.hpp"
#include "support/periodic_pack.hpp"
#include "support/physics_setup.hpp"

namespace dem {
namespace {

using test::damped_periodic_scene;

template <class View>
bool same_bits(const View& a, const View& b, int rows) {
  for (int k = 0; k < rows; ++k)
    for (int c = 0; c < static_cast<int>(a.extent(1)); ++c)
      if (std::memcmp(&a(k, c), &b(k, c), sizeof(Real)) != 0) return false;
  return true;
}

// The scene's law, with its dashpots.
LinearLaw damped_linear_law() {
  LinearLaw law;
  law.kn = 1e6;
  law.ks = 0.3e6;
  law.mu = 0.5;
  law.zeta_n = 0.3;
  law.zeta_s = 0.2;
  return law;
}

// The settled pack with its balls in the order `order`, random velocities and spins, and
// the half pair list of every pair within 10 % of a diameter.
struct PairScene {
  ParticleViews p;
  Box box;
  PairList pairs;
  ReverseIndex reverse;
};
PairScene pair_scene(Engine& e, const Scene& scene, const std::vector<int>& order, Rng& rng) {
  PairScene ps;
  const auto x = e.positions();
  const auto r = e.radii();
  const auto mass = e.masses();
  ParticleViews& p = ps.p;
  p.allocate(e.ball_count());
  for (int i = 0; i < p.n; ++i) {
    p.gid(i) = i;
    p.radius(i) = r[order[i]];
    p.mass(i) = mass[order[i]];
    for (int a = 0; a < 3; ++a) {
      p.x(i, a) = x[order[i]][a];
      p.v(i, a) = rng.uniform(-0.01, 0.01);
      p.w(i, a) = rng.uniform(-5, 5);
    }
  }
  CellGrid grid;
  const double skin = 0.1 * 2 * scene.material.radius, cut = 2 * scene.material.radius + skin;
  for (int a = 0; a < 3; ++a) {
    ps.box.periodic[a] = grid.periodic[a] = 1;
    ps.box.lo[a] = grid.lo[a] = e.box_lo()[a];
    ps.box.len[a] = e.box_length()[a];
    grid.n[a] = static_cast<int>(ps.box.len[a] / cut);
    grid.cell[a] = ps.box.len[a] / grid.n[a];
  }
  Kokkos::DefaultExecutionSpace exec;
  ps.pairs = build_pair_list(exec, p, ps.box, grid, bin_particles(exec, p, grid), skin);
  ps.reverse = build_reverse_index(exec, p.n, ps.pairs);
  return ps;
}

// The generic kernel, pair by pair.
template <class Law>
void generic_pair_forces(const Law& law, const ParticleViews& p, const ContactSet<Law>& set,
                         const Box& box, Real dt) {
  const PairKernel<Law> pk = make_pair_kernel(law, p, set, box, dt);
  for (int i = 0; i < p.n; ++i)
    for (int k = set.pairs.offset(i); k < set.pairs.offset(i + 1); ++k)
      pk(i, k, load3(p.x, i), load3(p.v, i), load3(p.w, i), p.radius(i), p.mass(i));
}

// 0, 1, ..., n - 1: the balls in the engine's order.
std::vector<int> identity_order(int n) {
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  return order;
}

// Runs both pair kernels on the settled pack with its balls in the order `order`; returns the
// number of 8-pair blocks whose first balls span at most five balls (vector loads in the
// fast path) and of wider ones (gathers).
std::pair<int, int> compare_pair_kernels(Engine& e, const Scene& scene,
                                         const std::vector<int>& order) {
  Rng rng(9);
  const PairScene ps = pair_scene(e, scene, order, rng);
  const ParticleViews& p = ps.p;
  const Box& box = ps.box;
  Kokkos::DefaultExecutionSpace exec;
  ContactSet<LinearLaw> fast, generic;
  fast.pairs = generic.pairs = ps.pairs;
  fast.reverse = generic.reverse = ps.reverse;
  const int count = fast.pairs.count;
  fast.reserve(count);
  generic.reserve(count);
  // Stored shear forces of up to 2 N against normal forces of about 1 N: sticking and
  // slipping pairs, and zero ones (no rotation of the history).
  for (int k = 0; k < count; ++k)
    for (int a = 0; a < 3; ++a)
      generic.history.shear(k, a) = fast.history.shear(k, a) =
          k % 5 == 0 ? 0.0 : rng.uniform(-1.2, 1.2);
  // Both code paths of the first balls' rows: blocks of 8 pairs spanning at most five first
  // balls (vector loads) and wider ones (gathers).
  int near = 0, wide = 0;
  for (int k0 = 0; k0 + 8 <= count; k0 += 8)
    ++(fast.pairs.first(k0 + 7) - fast.pairs.first(k0) <= 4 ? near : wide);

  const LinearLaw law = damped_linear_law();
  const Real dt = 1e-7;
  compute_pair_forces(exec, law, p, fast, box, dt);
  exec.fence();
  generic_pair_forces(law, p, generic, box, dt);
  int touching = 0, slipping = 0;  // slip: tangential force at the Coulomb limit
  for (int k = 0; k < count; ++k) {
    if (!(generic.results.overlap(k) > 0)) continue;
    ++touching;
    const int i = generic.pairs.first(k), j = generic.pairs.second(k);
    const V3 d = box.delta(load3(p.x, i), load3(p.x, j));
    const V3 n = (1 / norm(d)) * d;
    const V3 f = load3(generic.results.force, k);
    const Real fn = dot(f, n);
    if (std::abs(norm(f - fn * n) - law.mu * std::abs(fn)) < 1e-9 * norm(f)) ++slipping;
  }
  EXPECT_GT(touching, count / 3);
  EXPECT_GT(slipping, 0);
  EXPECT_TRUE(same_bits(fast.results.force, generic.results.force, count));
  EXPECT_TRUE(same_bits(fast.results.torque, generic.results.torque, count));
  EXPECT_TRUE(same_bits(fast.history.shear, generic.history.shear, count));
  int overlap_mismatches = 0;
  for (int k = 0; k < count; ++k)
    overlap_mismatches +=
        std::memcmp(&fast.results.overlap(k), &generic.results.overlap(k), sizeof(Real)) != 0;
  EXPECT_EQ(overlap_mismatches, 0);
  return {near, wide};
}

// The comparisons below prove something only where the build carries the fast paths. A build
// for a CPU with AVX-512 that compiled none (baseline x86-64 flags: the openmp-baseline preset,
// DEM_NATIVE=OFF) compares the generic kernels with themselves, so it fails here (issue 35).
// A build that turned them off on purpose (DEM_SIMD=OFF, or a device build) skips, saying so.
TEST(FastPaths, AreCompiledWhereTheCpuHasAvx512) {
#if defined(DEM_HAVE_AVX512)
  SUCCEED() << "AVX-512 fast paths compiled";
#elif defined(DEM_NO_SIMD)
  GTEST_SKIP() << "fast paths turned off (DEM_SIMD=OFF or a device build): the comparisons "
                  "below run the generic kernels on both sides";
#else
  const bool cpu_has_avx512 =
      __builtin_cpu_supports("avx512f") != 0 && __builtin_cpu_supports("avx512dq") != 0;
  EXPECT_FALSE(cpu_has_avx512)
      << "this CPU has AVX-512F/DQ but the build compiled no fast path (built without "
         "-march=native, DEM_NATIVE=OFF?): the engine runs its slow kernels and the fast-path "
         "tests compare the generic kernels with themselves";
#endif
}

TEST(FastPaths, LinearPairKernelIsBitIdenticalToTheGenericKernel) {
  const Scene scene = damped_periodic_scene();
  Engine e(engine_settings(scene, default_backend()), random_pack(pack_request(scene)), {});
  grow_and_settle(e, scene);
  std::vector<int> order = identity_order(e.ball_count());
  EXPECT_GT(compare_pair_kernels(e, scene, order).first, 10);
  Rng rng(4);  // shuffled: the last balls own few pairs, so some blocks span many balls
  for (std::size_t i = order.size() - 1; i > 0; --i)
    std::swap(order[i], order[static_cast<std::size_t>(rng.uniform(0.0, i + 1.0))]);
  EXPECT_GT(compare_pair_kernels(e, scene, order).second, 0);
}

// The bond strengths of a comparison: infinite and fixed (the bench scene: none stored per
// pair), drawn per bond (stored, some weak enough to break), or fixed and finite (not stored;
// some bonds break).
enum class Strengths { unbreakable, drawn, fixed };

// Each element's parameters of the 1,000-ball bench scene (configs/bench/burgers_bonded_1k.toml).
// frictional_ks > 0: bonds.unbonded_shear = "frictional" (a linear spring in shear at every
// contact without an intact bond).
template <bool E, bool F, bool B>
BurgersLaw<E, F, B> bench_burgers_law(Strengths strengths, int capacity, Real dt,
                                      Real frictional_ks = 0) {
  const bool breakable = strengths != Strengths::unbreakable;
  const Real inf = std::numeric_limits<Real>::infinity();
  BurgersLaw<E, F, B> law;
  law.normal.compression = {1e6, 1e7, 1e6, 5e6};
  law.normal.ec = 1e6;
  law.normal.tension = {1e6, 1e7, 1e6, 5e6};
  law.shear.params = {1e5, 1e6, 1e5, 5e5};
  law.shear.frictional_ks = frictional_ks;
  law.mu = 0.5;
  law.bonds.removed_friction = 0.3;
  law.bonds.bond_new_contacts = breakable;
  law.bonds.strength = strengths == Strengths::drawn   ? BondStrength{2.0, 0.5, 2.0, 0.5, 7}
                       : strengths == Strengths::fixed ? BondStrength{100, 0, 2.5, 0, 7}
                                                       : BondStrength{inf, 0, inf, 0, 7};
  law.bonds.log = {Kokkos::View<BreakEvent*, MemSpace>("breaks", capacity),
                   Kokkos::View<int, MemSpace>("break_count")};
  law.prepare(dt);
  return law;
}

// History drawn from `seed` (the same for both sets). Breakable: finite strengths, one bond
// in about 400 weak enough to break this step, and untouched unbonded pairs that bond.
template <bool E, bool F, bool B>
void draw_burgers_history(const ContactSet<BurgersLaw<E, F, B>>& set, const ParticleViews& p,
                          const Box& box, bool breakable, std::uint64_t seed) {
  Rng rng(seed);
  const auto& h = set.history;
  const Real inf = std::numeric_limits<Real>::infinity();
  for (int k = 0; k < set.pairs.count; ++k) {
    const int i = set.pairs.first(k), j = set.pairs.second(k);
    const Real u = p.radius(i) + p.radius(j) - norm(box.delta(load3(p.x, i), load3(p.x, j)));
    h.n.u_prev(k) = k % 8 == 3 ? -u : u * rng.uniform(0.5, 1.5);  // 1 in 8 changes side
    h.n.f(k) = rng.uniform(-1, 1);
    h.n.uk(k) = rng.uniform(-1e-6, 1e-6);
    if constexpr (F) {
      // A = 0 (forms now), A = -1 (shut: reopens once T > 0), T about 0 (shuts or reopens).
      const int kind = k % 9;
      h.n.film.aspect_ratio(k) = kind == 0 ? 0.0 : kind == 1 ? -1.0 : rng.uniform(4, 16);
      h.n.film.half_thickness(k) =
          kind == 1 || kind == 2 ? rng.uniform(-1e-6, 1e-6) : rng.uniform(2e-5, 8e-5);
    }
    for (int c = 0; c < 3; ++c) {
      h.s.f(k, c) = k % 5 == 0 ? 0.0 : rng.uniform(-1.5, 1.5);
      h.s.uk(k, c) = k % 5 == 0 ? 0.0 : rng.uniform(-1e-6, 1e-6);
    }
    if constexpr (B) {
      const double draw = rng.uniform(0, 1);
      int state = draw < 0.6 ? kBonded : draw < 0.75 ? kUnbonded : draw < 0.9 ? kBroken : kRemoved;
      if (breakable && state == kUnbonded && rng.uniform(0, 1) < 0.9) state = kBroken;
      const bool weak = breakable && rng.uniform(0, 1) < 0.0025;
      h.b.state(k) = state;
      if (h.b.stores_strengths()) {
        h.b.phi_n(k) = weak ? 0.01 : breakable ? 100 : inf;
        h.b.phi_s(k) = weak ? 0.0 : breakable ? 100 : inf;
      }
    }
  }
}

// Every array of a history, in order, as bytes.
template <class History>
std::vector<std::pair<std::string, std::vector<char>>> history_bytes(const History& h) {
  std::vector<std::pair<std::string, std::vector<char>>> out;
  h.each([&](const char* name, const auto& v) {
    const char* begin = reinterpret_cast<const char*>(v.data());
    out.emplace_back(name, std::vector<char>(begin, begin + v.span() * sizeof(*v.data())));
  });
  return out;
}

// The fast and the generic Burgers kernel from the same state; returns the breaks logged.
template <bool E, bool F, bool B>
int compare_burgers_kernels(const PairScene& ps, Strengths strengths, Real frictional_ks = 0) {
  const bool breakable = strengths != Strengths::unbreakable;
  using Law = BurgersLaw<E, F, B>;
  const int count = ps.pairs.count;
  const Real dt = 1e-7;
  Kokkos::DefaultExecutionSpace exec;
  const Law fast_law = bench_burgers_law<E, F, B>(strengths, count, dt, frictional_ks);
  const Law generic_law = bench_burgers_law<E, F, B>(strengths, count, dt, frictional_ks);
  ContactSet<Law> fast, generic;
  fast.pairs = generic.pairs = ps.pairs;
  fast.reverse = generic.reverse = ps.reverse;
  fast.reserve(count, strengths == Strengths::drawn);
  generic.reserve(count, strengths == Strengths::drawn);
  draw_burgers_history(fast, ps.p, ps.box, breakable, 21);
  draw_burgers_history(generic, ps.p, ps.box, breakable, 21);
  compute_pair_forces(exec, fast_law, ps.p, fast, ps.box, dt);
  exec.fence();
  generic_pair_forces(generic_law, ps.p, generic, ps.box, dt);
  EXPECT_TRUE(same_bits(fast.results.force, generic.results.force, count));
  EXPECT_TRUE(same_bits(fast.results.torque, generic.results.torque, count));
  EXPECT_EQ(std::memcmp(fast.results.overlap.data(), generic.results.overlap.data(),
                        count * sizeof(Real)),
            0);
  const auto a = history_bytes(fast.history), b = history_bytes(generic.history);
  EXPECT_EQ(a.size(), b.size());
  for (std::size_t q = 0; q < a.size() && q < b.size(); ++q)
    EXPECT_TRUE(a[q].second == b[q].second) << "history array " << a[q].first;
  const int breaks = fast_law.bonds.log.count(), generic_breaks = generic_law.bonds.log.count();
  EXPECT_EQ(breaks, generic_breaks);
  // The draws reach both sides of U = 0 among the engaged pairs, and some pairs slip.
  int tension = 0, compression = 0, slipping = 0;
  for (int k = 0; k < count; ++k) {
    const Real u = generic.results.overlap(k);
    if (norm2(load3(generic.results.force, k)) == 0) continue;
    ++(u > 0 ? compression : tension);
    const int i = ps.pairs.first(k), j = ps.pairs.second(k);
    const V3 d = ps.box.delta(load3(ps.p.x, i), load3(ps.p.x, j));
    const V3 n = (1 / norm(d)) * d, f = load3(generic.results.force, k);
    const Real fn = dot(f, n);
    if (std::abs(norm(f - fn * n) - 0.5 * fn) < 1e-9 * norm(f)) ++slipping;
  }
  EXPECT_GT(compression, count / 4);
  if (B) {
    EXPECT_GT(tension, count / 20);
  }
  EXPECT_GT(slipping, 0);
  return breaks;
}

template <bool E, bool F, bool B>
void compare_burgers_kernels_both_ways(const PairScene& ps, Real frictional_ks = 0) {
  SCOPED_TRACE(::testing::Message() << "BurgersLaw<" << E << ", " << F << ", " << B
                                    << ">, frictional Ks " << frictional_ks);
  const int unbreakable_breaks =
      compare_burgers_kernels<E, F, B>(ps, Strengths::unbreakable, frictional_ks);
  EXPECT_EQ(unbreakable_breaks, 0);
  if (B) {
    const int drawn_breaks = compare_burgers_kernels<E, F, B>(ps, Strengths::drawn, frictional_ks);
    EXPECT_GT(drawn_breaks, 0);
    const int fixed_breaks = compare_burgers_kernels<E, F, B>(ps, Strengths::fixed, frictional_ks);
    EXPECT_GT(fixed_breaks, 0);
  }
}

// The settled periodic pack's pairs, with drawn velocities: the Burgers comparisons' scene.
PairScene burgers_pair_scene() {
  const Scene scene = damped_periodic_scene();
  Engine e(engine_settings(scene, default_backend()), random_pack(pack_request(scene)), {});
  grow_and_settle(e, scene);
  std::vector<int> order = identity_order(e.ball_count());
  Rng rng(12);
  return pair_scene(e, scene, order, rng);
}

TEST(FastPaths, BurgersPairKernelIsBitIdenticalToTheGenericKernel) {
  const PairScene ps = burgers_pair_scene();
  ASSERT_GT(ps.pairs.count % 8, 0) << "the pair list should leave a tail after blocks of 8";
  compare_burgers_kernels_both_ways<true, true, true>(ps);
  compare_burgers_kernels_both_ways<false, true, true>(ps);
  compare_burgers_kernels_both_ways<true, false, true>(ps);
  compare_burgers_kernels_both_ways<false, false, true>(ps);
  compare_burgers_kernels_both_ways<true, false, false>(ps);
  compare_burgers_kernels_both_ways<false, false, false>(ps);
}

// bonds.unbonded_shear = "frictional" (SPEC 11): the contacts without an intact bond take a
// linear shear spring, in the fast path too (lanes masked by the bond state).
TEST(FastPaths, BurgersPairKernelWithFrictionalUnbondedShearIsBitIdenticalToTheGenericKernel) {
  const PairScene ps = burgers_pair_scene();
  const Real ks = 2e5;  // N/m, of the order of the shear Maxwell spring
  compare_burgers_kernels_both_ways<true, true, true>(ps, ks);
  compare_burgers_kernels_both_ways<false, true, true>(ps, ks);
  compare_burgers_kernels_both_ways<true, false, true>(ps, ks);
  compare_burgers_kernels_both_ways<false, false, true>(ps, ks);
  compare_burgers_kernels_both_ways<false, false, false>(ps, ks);
}

// The settled box tiled 3 x 3 x 4, at least kStealMinBalls balls: the fast kernels split it by
// work stealing (kernels/schedule.hpp) and still give the bits of the generic kernel run
// pair by pair on one thread.
TEST(FastPaths, PairKernelsThatStealWorkAreBitIdenticalToTheGenericKernel) {
  Scene scene = damped_periodic_scene();
  scene.pack.tile = {3, 3, 4};
  Engine e(engine_settings(scene, default_backend()), random_pack(pack_request(scene)), {});
  grow_and_settle(e, scene);
  ASSERT_TRUE(steal_work(e.ball_count())) << e.ball_count() << " balls";
  std::vector<int> order = identity_order(e.ball_count());
  EXPECT_GT(compare_pair_kernels(e, scene, order).first, 10);
  Rng rng(12);
  const PairScene ps = pair_scene(e, scene, order, rng);
  compare_burgers_kernels_both_ways<true, true, true>(ps);
  compare_burgers_kernels_both_ways<true, false, false>(ps);
}

// A deep copy of every per-ball array (the per-ball step writes x, v, w, f and m).
ParticleViews copy_of(const ParticleViews& p) {
  ParticleViews c;
  c.allocate(p.n);
  Kokkos::deep_copy(c.gid, p.gid);
  Kokkos::deep_copy(c.x, p.x);
  Kokkos::deep_copy(c.v, p.v);
  Kokkos::deep_copy(c.w, p.w);
  Kokkos::deep_copy(c.x_ref, p.x_ref);
  Kokkos::deep_copy(c.radius, p.radius);
  Kokkos::deep_copy(c.mass, p.mass);
  Kokkos::deep_copy(c.inertia, p.inertia);
  return c;
}

WallContactState<LinearLaw> wall_state_of(int walls, int n, Rng& rng) {
  WallContactState<LinearLaw> ws;
  for (int w = 0; w < walls; ++w) {
    ws.history[w] = LinearLaw::allocate(n);
    ws.force[w] = Vec3View("wall_force", n);
    for (int b = 0; b < n; ++b)
      for (int a = 0; a < 3; ++a) ws.history[w].shear(b, a) = b % 3 ? 0.0 : rng.uniform(-0.5, 0.5);
  }
  return ws;
}

// The per-ball step on the settled pack with pair results from the linear law, two platens
// and a shrinking cylinder cutting through it, gravity, local damping and a deforming box: the
// fast path (no clumps) against the generic kernel (has_clumps routes there; no ball is a
// clump member, so it computes the same step).
TEST(FastPaths, PerBallStepIsBitIdenticalToTheGenericKernel) {
  const Scene scene = damped_periodic_scene();
  Engine e(engine_settings(scene, default_backend()), random_pack(pack_request(scene)), {});
  grow_and_settle(e, scene);
  std::vector<int> order = identity_order(e.ball_count());
  Rng rng(5);
  PairScene ps = pair_scene(e, scene, order, rng);
  ASSERT_GT(ps.p.n % 8, 0) << "the pack should leave a tail of balls after blocks of 8";
  ParticleViews& p = ps.p;
  for (int b = 0; b < p.n; ++b) {
    p.inertia(b) = 0.4 * p.mass(b) * p.radius(b) * p.radius(b);
    for (int a = 0; a < 3; ++a) p.x_ref(b, a) = p.x(b, a) + rng.uniform(-1e-5, 1e-5);
  }
  Kokkos::DefaultExecutionSpace exec;
  ContactSet<LinearLaw> set;
  set.pairs = ps.pairs;
  set.reverse = ps.reverse;
  set.reserve(set.pairs.count);
  const LinearLaw law = damped_linear_law();
  const Real dt = 1e-7;
  compute_pair_forces(exec, law, p, set, ps.box, dt);
  exec.fence();
  const PairData pd{set.pairs, set.reverse, set.results};

  WallSet walls;
  walls.count = 3;
  const Real z_lo = ps.box.lo[2], z_len = ps.box.len[2];
  walls.wall[0] = {kPlaten, 1, {0, 0, z_lo + 0.3 * z_len}, {0, 0, 1}, 1.0, 0, {0, 0, 0}, 0};
  walls.wall[1] = {kPlaten, 1, {0, 0, z_lo + 0.7 * z_len}, {0, 0, -1}, 1.0, 0, {0, 0, -0.01}, 0};
  const Real cx = ps.box.lo[0] + 0.5 * ps.box.len[0], cy = ps.box.lo[1] + 0.5 * ps.box.len[1];
  walls.wall[2] = {kCylinder,           1, {cx, cy, z_lo}, {0, 0, 1},
                   0.4 * ps.box.len[0], 0, {0, 0, 0},      -0.02};
  WallLaws<LinearLaw> laws;
  for (int w = 0; w < walls.count; ++w) laws.l[w] = law;
  MotionParams mp;
  mp.dt = dt;
  mp.gravity[2] = -9.81;
  mp.alpha = 0.3;
  mp.remap[2] = 1 - 1e-6;

  ParticleViews pf = copy_of(p), pg = copy_of(p);
  Rng wall_rng(6), same_rng(6);
  const auto ws_fast = wall_state_of(walls.count, p.n, wall_rng);
  const auto ws_generic = wall_state_of(walls.count, p.n, same_rng);
  const double d2_fast = integrate(exec, pf, pd, walls, laws, ws_fast, ps.box, mp, false);
  const double d2_generic = integrate(exec, pg, pd, walls, laws, ws_generic, ps.box, mp, true);
  exec.fence();
  EXPECT_EQ(std::memcmp(&d2_fast, &d2_generic, sizeof(double)), 0);
  EXPECT_TRUE(same_bits(pf.x, pg.x, p.n));
  EXPECT_TRUE(same_bits(pf.v, pg.v, p.n));
  EXPECT_TRUE(same_bits(pf.w, pg.w, p.n));
  EXPECT_TRUE(same_bits(pf.f, pg.f, p.n));
  EXPECT_TRUE(same_bits(pf.m, pg.m, p.n));
  for (int w = 0; w < walls.count; ++w) {
    EXPECT_TRUE(same_bits(ws_fast.force[w], ws_generic.force[w], p.n)) << "wall " << w;
    EXPECT_TRUE(same_bits(ws_fast.history[w].shear, ws_generic.history[w].shear, p.n))
        << "wall " << w;
    int touching = 0;
    for (int b = 0; b < p.n; ++b) touching += norm2(load3(ws_generic.force[w], b)) > 0;
    EXPECT_GT(touching, 10) << "wall " << w;
  }
}

}  // namespace
}  // namespace dem
