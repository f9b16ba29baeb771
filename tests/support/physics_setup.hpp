// Small engine set-ups shared by the analytic tests: direct (contact-level) stiffness, no
// damping, no gravity, so closed-form results apply.
#pragma once

#include <cmath>
#include <numbers>

#include "engine/engine.hpp"

namespace dem::testing {

inline constexpr double kDensity = 2630.0;

inline double ball_mass(double r) { return kDensity * 4.0 / 3.0 * std::numbers::pi * r * r * r; }

inline EngineSettings plain_settings(double kn, double ks, double mu, double skin = 1e-4) {
  EngineSettings s;
  s.density = kDensity;
  LinearLaw law;
  law.kn = kn;
  law.ks = ks;
  law.mu = mu;
  s.ball_law = law;
  s.skin = skin;
  s.local_damping = 0.0;
  return s;
}

inline WallState platen(const std::string& name, Vec3 point, Vec3 normal, double radius, double kn,
                        double ks = 0.0, double mu = 0.0) {
  WallState w;
  w.name = name;
  w.type = kPlaten;
  w.point = point;
  w.normal = normal;
  w.radius = radius;
  w.law.kn = kn;
  w.law.ks = ks;
  w.law.mu = mu;
  return w;
}

inline WallState cylinder(const std::string& name, double radius, double height, double kn) {
  WallState w;
  w.name = name;
  w.type = kCylinder;
  w.radius = radius;
  w.height = height;
  w.law.kn = kn;
  return w;
}

inline double norm3(const Vec3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

}  // namespace dem::testing
