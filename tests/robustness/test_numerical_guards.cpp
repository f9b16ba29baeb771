// Silent numerical failures named by the guards, and their messages (issue 34.10, 34.11): a
// collapsing timestep, balls that fell through a platen, a pack denser than solid, guard
// messages counted in main-stage steps, and a second stop signal that changed the exit status
// under the first one's message.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>

#include "drivers/run_flags.hpp"
#include "scene/load_scene.hpp"
#include "scene/scene_error.hpp"
#include "support/scene_engine.hpp"

namespace dem {
namespace {

using namespace dem::test;
using ::testing::HasSubstr;

constexpr double kR = 1e-3;

// A ball squeezed by 1 um between two platens, at rest: it never moves. (Not named "top" and
// "bottom": platens closer than a ball diameter end a stage as a collapsed specimen.)
Scene squeezed_scene(double kw) {
  Scene s = ball_scene(kR, 1e7, 0.0);
  s.walls.push_back(platen_settings("lower", {0, 0, 0}, {0, 0, 1}, 5e-3, kw));
  s.walls.push_back(platen_settings("upper", {0, 0, 2 * kR - 2e-6}, {0, 0, -1}, 5e-3, kw));
  return s;
}

// Issue 34.10: a contact that stiffens without bound drives the re-estimated timestep down by
// orders of magnitude; before, the run crawled on to exit 0 (dt 4.1e-5 -> 2.5e-13 s).
TEST(NumericalGuards, ACollapsingTimestepStopsTheRunNamingTheCause) {
  Scene s = squeezed_scene(1e9);
  s.timestep.update_every = 10;
  s.run.steps = 600;
  auto e = scene_engine(s, BallInput{{{0, 0, kR - 1e-6}}, {kR}});
  Engine& engine = *e;
  engine.set_timestep(1e-8);
  engine.cycle(50);  // steps before the main stage: messages must not count them
  StageRecords rec;
  try {
    // The walls stiffen twofold every 10 steps from step 100 (dt follows, 1/sqrt(2) each).
    run_stage(engine, s, rec, [&](const Engine&, const MainStageState& st) {
      if (st.done >= 100 && st.done % 10 == 0)
        for (WallState& w : engine.walls()) w.law.kn *= 2;
    });
    FAIL() << "the timestep fell to " << engine.timestep() << " s and the run went on";
  } catch (const UnstableRun& err) {
    EXPECT_THAT(err.what(), HasSubstr("timestep collapsed"));
    // 20 doublings lower dt by 2^10 > 1e3: at main-stage step 300 (engine step 350).
    EXPECT_THAT(err.what(), HasSubstr("at main-stage step 300 "));
  }
}

// Issue 34.10: every ball fell through the bottom platen under large gravity and the run
// finished (exit 0, no contacts).
TEST(NumericalGuards, BallsThatFellThroughAPlatenStopTheRun) {
  Scene s = ball_scene(kR, 1e7, 0.0);
  s.walls.push_back(platen_settings("bottom", {0, 0, 0}, {0, 0, 1}, 5e-3, 1e-3));
  s.motion.gravity = {0, 0, -1e4};
  s.run.steps = 20000;
  s.run.max_overlap = 0;  // the overlap check would stop it first, as the ball passes
  auto e = scene_engine(s, BallInput{{{0, 0, kR + 1e-4}}, {kR}, {{0, 0, -1}}});
  StageRecords rec;
  try {
    run_stage(*e, s, rec);
    FAIL() << "the ball is at z = " << e->positions()[0][2] << " m and the run finished";
  } catch (const UnstableRun& err) {
    EXPECT_THAT(err.what(), HasSubstr("every ball has passed through platen 'bottom'"));
  }
}

// Issue 34.10: material.radius_spread = 0.9 packed at solid fraction 1.13 without a word;
// the porosity's ball count takes every ball at the mean radius.
TEST(NumericalGuards, APackDenserThanSolidIsRefusedNamingTheKey) {
  // The default scene packs at porosity 0.37: a spread s gives (1 - 0.37)(1 + s^2).
  try {
    load_default_scene({"material.radius_spread=0.9"});
    FAIL() << "a pack of solid fraction 1.14 was accepted";
  } catch (const SceneError& err) {
    EXPECT_THAT(err.what(), HasSubstr("material.radius_spread"));
    EXPECT_THAT(err.what(), HasSubstr("solid fraction <= 1"));
    EXPECT_THAT(err.what(), HasSubstr("give 1.14"));
  }
  EXPECT_NO_THROW(load_default_scene({"material.radius_spread=0.7"}));  // 0.939
}

// Issue 34.11: SIGINT then SIGTERM printed "interrupted by SIGINT" and the process died of the
// SIGTERM (exit 143) while it wrote the summary. The first stop signal now stands.
TEST(NumericalGuards, ASecondStopSignalNeitherKillsTheRunNorChangesItsStatus) {
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    stop_deferred().store(false);  // the main stage is over: the summary is being written
    stop_request().store(SIGINT);  // the run stops for a SIGINT
    driver::on_stop_signal(SIGTERM);
    _exit(stop_request().load() == SIGINT ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the second signal replaced the first";
}

}  // namespace
}  // namespace dem
