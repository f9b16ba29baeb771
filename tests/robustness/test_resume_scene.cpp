// Issue 34 defect 5: `--resume` checks DIR/scene.toml against the checkpoint's record of the
// scene; a hand edit outside the run-length keys (kn, friction) is refused, exit 2.
#include <gtest/gtest.h>

#include <regex>

#include "robustness/robustness_common.hpp"
#include "run/resume_scene_check.hpp"

namespace dem::robustness {
namespace {

const std::string kRecorded =
    "# Scene from a.toml\n[run]\nsteps = 100  # steps\ntime = 0.0  # s\n[material]\nkn = 2e7  "
    "# N/m\n[[wall]]\nname = \"bottom\"\nkn = 1e8\n[[wall]]\nname = \"top\"\nkn = 1e8\n";

TEST(ResumeScene, RunLengthMayChangeAndTheSourceLineIsNoDifference) {
  std::string now = e2e::replace_once(kRecorded, "steps = 100", "steps = 300");
  now = e2e::replace_once(now, "a.toml", "runs/x/scene.toml");
  EXPECT_NO_THROW(check_resume_scene(kRecorded, now, "x/scene.toml", "x/checkpoint.h5"));
}

// A stop key a later engine added (run.max_distortional_strain) is missing from the scene an
// earlier engine's checkpoint recorded: the run still goes on, with the stop set or not.
TEST(ResumeScene, StopKeyMissingFromAnEarlierEnginesSceneIsNoDifference) {
  for (const char* stop : {"0.0", "0.085"}) {
    const std::string now = e2e::replace_once(
        kRecorded, "time = 0.0  # s\n",
        std::string("time = 0.0  # s\nmax_distortional_strain = ") + stop + "  # -\n");
    EXPECT_NO_THROW(check_resume_scene(kRecorded, now, "x/scene.toml", "x/checkpoint.h5")) << stop;
  }
  // Any other key missing is still refused.
  expect_refused(
      [] {
        check_resume_scene(kRecorded, e2e::replace_once(kRecorded, "kn = 2e7  # N/m\n", ""), "s",
                           "c");
      },
      {"keys"});
}

TEST(ResumeScene, ChangedPhysicsIsRefusedNamingTheKey) {
  expect_refused(
      [] {
        check_resume_scene(kRecorded, e2e::replace_once(kRecorded, "kn = 2e7", "kn = 4e7"),
                           "x/scene.toml", "x/checkpoint.h5");
      },
      {"x/scene.toml", "x/checkpoint.h5", "material.kn", "4e7"});
  // The second wall's kn: walls are told apart by position.
  const std::string top = e2e::replace_once(kRecorded, "\"top\"\nkn = 1e8", "\"top\"\nkn = 3e8");
  expect_refused([&] { check_resume_scene(kRecorded, top, "s", "c"); }, {"wall[1].kn"});
  expect_refused([&] { check_resume_scene(kRecorded, kRecorded + "[extra]\nx = 1\n", "s", "c"); },
                 {"keys"});
}

TEST(ResumeScene, HandEditedSceneTomlIsRefusedByTheCli) {
  const fs::path dir = e2e::test_dir() / "run";
  ASSERT_EQ(run_dem({"run", e2e::compress_smoke(), "--out", dir.string(), "--threads", "1", "--set",
                     "run.steps=40", "--checkpoint-every", "20"})
                .status,
            0);
  const fs::path scene = dir / "scene.toml";
  std::string text = dem::test::read_text_file(scene);
  // The first `friction = ...` line is [material]'s (ball-ball); a user's edit of it.
  const std::regex friction(R"(\nfriction = [^ \n]+)");
  ASSERT_TRUE(std::regex_search(text, friction));
  text = std::regex_replace(text, friction, "\nfriction = 0.9",
                            std::regex_constants::format_first_only);
  dem::test::write_text_file(scene, text);
  const std::string summary = dem::test::read_text_file(dir / "summary.json");
  const DemResult r = run_dem({"run", "--resume", dir.string(), "--set", "run.steps=60"});
  EXPECT_EQ(r.status, 2) << r.describe();
  EXPECT_NE(r.err.find("material.friction"), std::string::npos) << r.err;
  EXPECT_EQ(dem::test::read_text_file(dir / "summary.json"), summary);
}

}  // namespace
}  // namespace dem::robustness
