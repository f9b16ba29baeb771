// Energy conservation without damping (SPEC 3): a jammed frictional periodic pack (no
// slip), perturbed and left to vibrate for 1e5 steps, keeps kinetic + elastic contact
// energy (normal 1/2 Kn U^2 and shear 1/2 |Fs|^2 / Ks) constant. Measured drift: ~2e-4.
#include <gtest/gtest.h>

#include <cstdio>

#include "pack/rng.hpp"
#include "protocol/pack_stage.hpp"
#include "protocol/scene_setup.hpp"
#include "support/physics_setup.hpp"

namespace dem {
namespace {

Scene dense_periodic_scene(double ks, double mu) {
  Scene s;
  s.run.seed = 7;
  s.material.radius = 0.94e-3;
  s.material.kn = 1e6;
  s.material.ks = ks;
  s.material.friction = mu;
  s.contact.stiffness = "contact";
  s.motion.local_damping = 0.0;
  s.domain.periodic = {true, true, true};
  s.domain.lo = {0, 0, 0};
  const double edge = 11.0e-3;
  s.domain.hi = {edge, edge, edge};
  s.pack.region = "box";
  s.pack.porosity = 0.35;  // above random close packing: a jammed, persistent network
  s.pack.grow_steps = 3000;
  s.pack.settle_steps = 3000;
  s.timestep.safety = 0.5;
  return s;
}

struct EnergyRecord {
  double drift, worst;
};

EnergyRecord run_energy(double ks, double mu, double perturbation) {
  const Scene scene = dense_periodic_scene(ks, mu);
  Engine e(engine_settings(scene, default_backend()), random_pack(pack_request(scene)), {});
  grow_and_settle(e, scene);
  EXPECT_GT(e.measure().coordination, 4.0);
  // Perturb: random velocities of about 1 mm/s.
  Rng rng(11);
  std::vector<Vec3> v(e.ball_count());
  for (auto& vi : v)
    vi = {rng.uniform(-perturbation, perturbation), rng.uniform(-perturbation, perturbation),
          rng.uniform(-perturbation, perturbation)};
  e.set_velocities(v);
  e.set_local_damping(0.0);
  e.set_timestep(0.2 * e.critical_timestep(false).t_crit);
  auto energy = [&] {
    const Measurements m = e.measure();
    return m.kinetic_energy + m.stored_energy;
  };
  const double e0 = energy();
  double worst = 0;
  for (int block = 0; block < 100; ++block) {
    e.cycle(1000);
    worst = std::max(worst, std::abs(energy() - e0) / e0);
  }
  const double drift = (energy() - e0) / e0;
  std::printf(
      "energy (ks %.3g, mu %.3g): E0 = %.6e J, relative drift after 1e5 steps %.3e, "
      "worst %.3e, %d balls, coordination %.2f\n",
      ks, mu, e0, drift, worst, e.ball_count(), e.measure().coordination);
  return {drift, worst};
}

TEST(Energy, FrictionalPackConservedOverOneHundredThousandSteps) {
  const EnergyRecord r = run_energy(0.8e6, 1e6, 1e-3);
  EXPECT_LT(std::abs(r.drift), 1e-3);
  EXPECT_LT(r.worst, 1e-3);
}

}  // namespace
}  // namespace dem
