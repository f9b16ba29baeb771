// The energy the guard judges (issue 33.3): kinetic from full-step velocities + stored, less
// the step's excess sum dt^2 |F|^2 / 8m (Measurements::step_energy_excess), the leapfrog's
// conserved energy of linear contacts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "verification/two_ball_impact.hpp"
#include "verification/verification_table.hpp"

namespace dem {
namespace {

using namespace dem::test;

// Between two steps in contact the leapfrog conserves kinetic (full-step) + stored - excess
// exactly; the steps where the contact starts and ends (the force's kink at U = 0) change it by
// -k U(n) U(n+1) / 2, at most (w dt)^2 / 4 of the impact's energy each.
TEST(ConservedEnergy, ConstantToRoundingWhileInContactAndWithinTheKinkBoundOverall) {
  Impact impact;
  impact.run();
  const double m_eff = 0.5 * impact.scene.material.density * 4.0 / 3.0 * std::numbers::pi *
                       Impact::kR * Impact::kR * Impact::kR;
  const double w_dt = std::sqrt(Impact::kK / m_eff) * impact.scene.timestep.fixed;
  int in_contact = 0;
  double excess = 0, inside_lo = 1e300, inside_hi = -1e300, worst = 0;
  const auto& rec = impact.rec.m;
  for (std::size_t q = 0; q < rec.size(); ++q) {
    const Measurements& m = rec[q];
    const double conserved = m.kinetic_energy + m.stored_energy - m.step_energy_excess;
    worst = std::max(worst, std::abs(conserved - impact.e0));
    if (m.contacts == 0) continue;
    ++in_contact;
    excess = std::max(excess, m.step_energy_excess);
    inside_lo = std::min(inside_lo, conserved);
    inside_hi = std::max(inside_hi, conserved);
  }
  ASSERT_GE(in_contact, 20);
  EXPECT_GT(excess / impact.e0, 1e-3);  // (w dt)^2 / 4 = 0.4 % at the deepest overlap
  record({"conserved_energy", "linear", "pair, t_c/25", 0, "conserved energy range in contact / E0",
          (inside_hi - inside_lo) / impact.e0, 0.0, 1e-9});
  record({"conserved_energy", "linear", "pair, t_c/25", 0,
          "largest departure / E0 (bound 2 (w dt)^2 / 4)", worst / impact.e0, 0.0,
          2 * 0.25 * w_dt * w_dt});
}

}  // namespace
}  // namespace dem
