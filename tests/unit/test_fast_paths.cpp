// The CPU fast paths must give bit-identical results to the generic kernels:
// - the linear pair kernel (kernels/contact/linear_avx512.hpp) against PairKernel<LinearLaw>
//   run pair by pair, on a dense pack with stored shear forces (some pairs slip);
// - the per-ball step (kernels/integrate_avx512.hpp, used when a scene has no walls and no
//   clumps): a wall far outside the pack touches no ball but routes the same scene through
//   the generic kernel, so the two runs differ only in the code path.
// On a build without the fast paths both sides take the generic code and the tests still
// check that the generic kernels agree with themselves.
#include <gtest/gtest.h>

#include <cstring>

#include "kernels/binning.hpp"
#include "kernels/contact/pair_forces.hpp"
#include "pack/rng.hpp"
#include "protocol/pack_stage.hpp"
#include "protocol/scene_setup.hpp"
#include "support/physics_setup.hpp"

namespace dem {
namespace {

Scene damped_periodic_scene() {
  Scene s;
  s.run.seed = 3;
  s.material.radius = 0.94e-3;
  s.material.kn = 1e6;
  s.material.ks = 0.3e6;
  s.material.friction = 0.5;
  s.contact.stiffness = "contact";
  s.contact.normal_damping = 0.3;
  s.contact.shear_damping = 0.2;
  s.motion.local_damping = 0.3;
  s.domain.periodic = {true, true, true};
  s.domain.lo = {0, 0, 0};
  s.domain.hi = {9.1e-3, 9.3e-3, 9.7e-3};
  s.pack.region = "box";
  s.pack.porosity = 0.36;
  s.pack.grow_steps = 1000;
  s.pack.settle_steps = 500;
  s.timestep.safety = 0.3;
  return s;
}

bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

template <class View>
bool same_bits(const View& a, const View& b, int rows) {
  for (int k = 0; k < rows; ++k)
    for (int c = 0; c < static_cast<int>(a.extent(1)); ++c)
      if (std::memcmp(&a(k, c), &b(k, c), sizeof(Real)) != 0) return false;
  return true;
}

// Runs both pair kernels on the settled pack with its balls in the order `order`; returns the
// number of 8-pair blocks whose first balls span at most five balls (vector loads in the
// fast path) and of wider ones (gathers).
std::pair<int, int> compare_pair_kernels(Engine& e, const Scene& scene,
                                         const std::vector<int>& order) {
  const auto x = e.positions();
  const auto r = e.radii();
  const auto mass = e.masses();
  ParticleViews p;
  p.allocate(e.ball_count());
  Rng rng(9);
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
  Box box;
  CellGrid grid;
  const double skin = 0.1 * 2 * scene.material.radius, cut = 2 * scene.material.radius + skin;
  for (int a = 0; a < 3; ++a) {
    box.periodic[a] = grid.periodic[a] = 1;
    box.lo[a] = grid.lo[a] = e.box_lo()[a];
    box.len[a] = e.box_length()[a];
    grid.n[a] = static_cast<int>(box.len[a] / cut);
    grid.cell[a] = box.len[a] / grid.n[a];
  }
  Kokkos::DefaultExecutionSpace exec;
  ContactSet<LinearLaw> fast, generic;
  fast.pairs = generic.pairs =
      build_pair_list(exec, p, box, grid, bin_particles(exec, p, grid), skin);
  fast.reverse = generic.reverse = build_reverse_index(exec, p.n, fast.pairs);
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

  LinearLaw law;
  law.kn = 1e6;
  law.ks = 0.3e6;
  law.mu = 0.5;
  law.zeta_n = 0.3;
  law.zeta_s = 0.2;
  const Real dt = 1e-7;
  compute_pair_forces(exec, law, p, fast, box, dt);
  exec.fence();
  const PairKernel<LinearLaw> pk{law,
                                 p,
                                 generic.results.force,
                                 generic.results.torque,
                                 generic.results.overlap,
                                 generic.history,
                                 generic.pairs.second,
                                 box,
                                 dt,
                                 law.uses_mass()};
  for (int i = 0; i < p.n; ++i)
    for (int k = generic.pairs.offset(i); k < generic.pairs.offset(i + 1); ++k)
      pk(i, k, load3(p.x, i), load3(p.v, i), load3(p.w, i), p.radius(i), p.mass(i));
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

TEST(FastPaths, LinearPairKernelIsBitIdenticalToTheGenericKernel) {
  const Scene scene = damped_periodic_scene();
  Engine e(engine_settings(scene, default_backend()), random_pack(pack_request(scene)), {});
  grow_and_settle(e, scene);
  std::vector<int> order(e.ball_count());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  EXPECT_GT(compare_pair_kernels(e, scene, order).first, 10);
  Rng rng(4);  // shuffled: the last balls own few pairs, so some blocks span many balls
  for (std::size_t i = order.size() - 1; i > 0; --i)
    std::swap(order[i], order[static_cast<std::size_t>(rng.uniform(0.0, i + 1.0))]);
  EXPECT_GT(compare_pair_kernels(e, scene, order).second, 0);
}

TEST(FastPaths, WallFreeStepIsBitIdenticalToTheGenericKernel) {
  const Scene scene = damped_periodic_scene();
  Engine e(engine_settings(scene, default_backend()), random_pack(pack_request(scene)), {});
  grow_and_settle(e, scene);
  ASSERT_GT(e.ball_count() % 8, 0) << "the pack should leave a tail of balls after blocks of 8";
  Rng rng(5);
  std::vector<Vec3> v(e.ball_count()), w(e.ball_count());
  for (std::size_t b = 0; b < v.size(); ++b)
    for (int a = 0; a < 3; ++a) v[b][a] = rng.uniform(-0.01, 0.01), w[b][a] = rng.uniform(-5, 5);

  auto run = [&](bool idle_wall) {
    std::vector<WallState> walls;
    if (idle_wall) walls.push_back(testing::platen("far", {0, 0, 1.0}, {0, 0, -1}, 1e-3, 1e6));
    EngineSettings settings = engine_settings(scene, default_backend());
    settings.strain_rate = {0, 0, -0.05};  // the affine remap of a deforming box
    BallInput balls;
    balls.x = e.positions();
    balls.r = e.radii();
    balls.v = v;
    balls.w = w;
    Engine run(settings, balls, walls);
    run.set_timestep(0.3 * run.critical_timestep(false).t_crit);
    run.cycle(3000);
    EXPECT_GT(run.measure().coordination, 3.0);
    return std::tuple{run.positions(), run.velocities(), run.angular_velocities()};
  };
  const auto [x_fast, v_fast, w_fast] = run(false);
  const auto [x_generic, v_generic, w_generic] = run(true);
  EXPECT_TRUE(same_bits(x_fast, x_generic));
  EXPECT_TRUE(same_bits(v_fast, v_generic));
  EXPECT_TRUE(same_bits(w_fast, w_generic));
}

}  // namespace
}  // namespace dem
