// Energies and the guards of the main stage (issue 33.2, 33.3): energies from full-step
// velocities, judged as the leapfrog conserves them, so that a stable elastic impact is not
// stopped; and guards that run between history records, so that a blow-up is stopped within
// a bounded number of steps whatever run.history_every is.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "verification/two_ball_impact.hpp"
#include "verification/verification_table.hpp"

namespace dem {
namespace {

using namespace dem::test;

constexpr double kR = Impact::kR, kK = Impact::kK;

// Issue 33.3: the half-step kinetic energy with the full-step stored one overshot the impact's
// energy by 6 % and the kinetic-energy guard stopped the run (exit 3).
TEST(EnergyGuardSteps, AStableElasticImpactAtAQuarterOfContactTimeIsNotStopped) {
  Impact impact;
  try {
    impact.run();
  } catch (const UnstableRun& err) {
    FAIL() << "a stable impact was stopped: " << err.what();
  }
  int in_contact = 0;
  double worst = 0;
  for (const Measurements& m : impact.rec.m) {
    if (m.contacts > 0) ++in_contact;
    worst = std::max(worst, std::abs(m.kinetic_energy + m.stored_energy - impact.e0));
  }
  ASSERT_GE(in_contact, 20);  // the records cover the whole contact (25 steps)
  // Full-step velocities: within (w dt)^2 / 4 = 0.4 % of the stored energy (before: 6 %).
  record({"energy_guard_steps", "linear", "pair, t_c/25", 0, "largest |kinetic + stored - E0| / E0",
          worst / impact.e0, 0.0, 0.005});
}

// Issue 33.2: with run.history_every beyond the run no record is taken between the first and
// the last, and no guard ran; the blow-up (dt raised to 2.75 times the estimate, beyond the
// stability limit of the squeezed ball) went on to the end of the run.
TEST(EnergyGuardSteps, ABlowUpIsStoppedWithinAHundredStepsWhateverTheHistoryInterval) {
  Scene s = ball_scene(kR, kK, 0.0);
  const double kw = 1e9, squeeze = 1e-6;
  s.walls.push_back(platen_settings("lower", {0, 0, 0}, {0, 0, 1}, 5e-3, kw));
  s.walls.push_back(platen_settings("upper", {0, 0, 2 * kR - 2 * squeeze}, {0, 0, -1}, 5e-3, kw));
  // Not "top" and "bottom": platens closer than a ball diameter end a stage as collapsed.
  s.run.history_every = 1000000000;
  s.run.steps = 1300;
  auto e = scene_engine(s, BallInput{{{0, 0, kR - squeeze}}, {kR}, {{0, 0, 1e-3}}});
  Engine& engine = *e;
  std::int64_t raised_at = -1, last_seen = -1;
  StageRecords rec;
  try {
    run_stage(engine, s, rec, [&](const Engine&, const MainStageState& st) {
      last_seen = st.done;
      if (st.done == 1000 && raised_at < 0) {
        engine.set_timestep(2.75 * engine.timestep());
        raised_at = st.done;
      }
    });
    FAIL() << "the blow-up ran to the end of the stage";
  } catch (const UnstableRun& err) {
    ASSERT_EQ(raised_at, 1000);
    record({"energy_guard_steps", "linear", "squeezed ball, dt x 2.75", 0,
            "steps from the blow-up to the stop (at most 100)", double(last_seen - raised_at), 0.0,
            100.0});
  }
  EXPECT_EQ(rec.m.size(), 1u);  // no history record in between: the guard ran on its own
}

}  // namespace
}  // namespace dem
