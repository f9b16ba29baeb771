// Test helper (header-only): a small frictional, damped pack in a fully periodic box (about
// 150 balls of 0.94 mm), packed by the scene's grow-and-settle stage. The fast-path and
// reordering tests run their kernels on it.
#pragma once

#include "scene/scene.hpp"

namespace dem::test {

inline Scene damped_periodic_scene() {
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

}  // namespace dem::test
