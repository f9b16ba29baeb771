// Closed forms for oblique impacts of solid spheres (I = 2/5 m R^2) against which the
// verification tests compare the engine (docs/verification.md).
//
// Normal impulse P = m_n (1 + e) vn (m_n = m at a wall, m/2 for two equal balls; vn the
// approach speed). The slip speed s of the contact points changes by 7/2 (1/m_n) times the
// tangential impulse J (1/m + R^2/I = 7/(2m) per ball).
// - Gross sliding (Chung & Ooi 2011, sec. 2.2; Maw, Barber & Fawcett 1976): if
//   |s0| >= 7/2 mu (1 + e) vn the contact slides throughout, J = -mu P sign(s0), whatever
//   the contact law, so long as the Coulomb limit is reached from the first step.
// - Sticking, linear springs: with ks / kn = 2/7 the tangential and normal oscillations of
//   the contact have one frequency, ks xi / (kn U) stays s0 / vn x 2/7, and if
//   |s0| <= 7/2 mu vn (e = 1) the contact never slips: s reverses, s' = -s0, and
//   J = -2 s0 (2/7) m_n.
#pragma once

#include <cmath>

namespace dem::test {

struct ObliqueImpact {
  double vn;          // m/s, normal approach speed of the contact
  double s0;          // m/s, initial slip speed of the contact points
  double mu, e;       // friction, normal restitution
  double mass_ratio;  // m_n / m: 1 at a wall, 1/2 for two equal balls
};

// Is the contact in the gross-sliding regime (with a relative margin)?
inline bool slides_throughout(const ObliqueImpact& c, double margin = 1.02) {
  return std::abs(c.s0) >= margin * 3.5 * c.mu * (1 + c.e) * c.vn;
}

// Does a linear contact with ks / kn = 2/7 stick throughout (e = 1)?
inline bool sticks_throughout(const ObliqueImpact& c, double margin = 0.98) {
  return std::abs(c.s0) <= margin * 3.5 * c.mu * c.vn;
}

// Tangential impulse on the first body / its mass, m/s (its velocity change along s).
inline double sliding_impulse_per_mass(const ObliqueImpact& c) {
  return -std::copysign(c.mu * (1 + c.e) * c.vn * c.mass_ratio, c.s0);
}
inline double sticking_impulse_per_mass(const ObliqueImpact& c) {
  return -2.0 * (2.0 / 7.0) * c.s0 * c.mass_ratio;
}

}  // namespace dem::test
