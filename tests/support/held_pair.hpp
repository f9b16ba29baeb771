// Two-ball engine harness for the contact-law tests: ball 0 at the origin, ball 1 on the
// unit axis n at the centre distance 2r - U. Both balls are held: before every step their
// positions, velocities and spins are set (Engine::set_positions / set_velocities /
// set_angular_velocities), so the one ball-ball contact sees exactly the prescribed overlap
// U and relative velocity, however large the contact force. The contact forms (or is
// bonded) with the law the engine holds; a contact new to the law is loaded by its overlap
// in its first step.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "support/physics_setup.hpp"

namespace dem::testing {

inline Vec3 scaled(const Vec3& a, double s) { return {s * a[0], s * a[1], s * a[2]}; }
inline double dot3(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

class HeldPair {
 public:
  // The pair starts at the overlap `overlap` along the unit `axis` (first ball -> second).
  HeldPair(const BallLaw& law, double dt, double overlap, Vec3 axis = {1, 0, 0}, double r = 1e-3)
      : r_(r), axis_(axis), e_(settings(law), BallInput{{{0, 0, 0}, centre(overlap)}, {r, r}}, {}) {
    e_.set_timestep(dt);
  }

  Engine& engine() { return e_; }
  const Vec3& axis() const { return axis_; }
  double radius() const { return r_; }
  // Centre of ball 1 at the overlap U.
  Vec3 centre(double overlap) const { return scaled(axis_, 2 * r_ - overlap); }

  // Bonds the pair at its current positions (it must be touching); returns the bonds made.
  int bond() { return e_.bond_contacts(); }

  // `steps` steps at the overlap U, ball 1 moving at v (ball 0 at rest, no spins).
  void hold(double overlap, Vec3 v = {0, 0, 0}, int steps = 1) {
    for (int s = 0; s < steps; ++s) {
      e_.set_positions({{0, 0, 0}, centre(overlap)});
      e_.set_velocities({{0, 0, 0}, v});
      e_.set_angular_velocities({{0, 0, 0}, {0, 0, 0}});
      e_.cycle(1);
    }
  }

  // One step at the overlap U and velocity v of ball 1: the record of the pair's contact
  // in that step (force and stored shear on ball 1, the engine's overlap). Reports a
  // failure, and returns NaNs, unless there is exactly that one contact.
  ContactRecord step(double overlap, Vec3 v = {0, 0, 0}) {
    hold(overlap, v);
    const auto c = e_.contacts();
    if (c.size() == 1 && c[0].i == 0 && c[0].j == 1) return c[0];
    ADD_FAILURE() << "expected the one contact (0, 1) at step " << e_.step_count() << ", got "
                  << c.size() << " contacts";
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return ContactRecord{0, 1, {nan, nan, nan}, {nan, nan, nan}, nan, -1, 0, 1, -1};
  }

  // The normal force on ball 1 along the axis (> 0 repulsive) of a record.
  double normal_force(const ContactRecord& c) const { return dot3(c.force, axis_); }

 private:
  static EngineSettings settings(const BallLaw& law) {
    EngineSettings s = plain_settings(0, 0, 0);
    s.ball_law = law;
    return s;
  }

  double r_;
  Vec3 axis_;
  Engine e_;
};

}  // namespace dem::testing
