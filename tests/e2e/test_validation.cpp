// perf/validate's results store and report generator (tools/validation/):
// tools/validation/selftest.py writes a synthetic store of the smoke tier, generates
// validation.md from it alone and checks that every SPEC 9 experiment has its section, every
// rule of tools/validation/rules.py judges and decides a verdict at its window and every
// figure exists; then a partial report (experiments removed from the store read "not run
// yet"), the runner's sessions with a fake `dem`, and the window and rule cases of
// selfcases.py (a window read in the wrong place or a moved threshold fails them)
// (about 20 s; no real `dem` run).
#include <gtest/gtest.h>

#include <cstdlib>

#include "e2e/e2e_common.hpp"

namespace dem::e2e {
namespace {

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

TEST(Validation, ReportFromSyntheticRuns) {
  const fs::path dir = test_dir();
  const fs::path script = configs_dir().parent_path() / "tools" / "validation" / "selftest.py";
  const char* env = std::getenv("DEM_PYTHON");
  const std::string python =
      env ? env : (fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3");
  const fs::path log = dir / "selftest.log";
  const std::string command =
      python + " " + quoted(script) + " " + quoted(dir / "out") + " > " + quoted(log) + " 2>&1";
  const int status = std::system(command.c_str());
  const std::string output = fs::exists(log) ? read_text_file(log) : "";
  ASSERT_EQ(status, 0) << command << "\n" << output;
  const std::string md = read_text_file(dir / "out" / "validation.md");
  for (const char* text :
       {"# Validation of the SPEC 9 experiments", "## SPEC 10 behaviours",
        "## Wall time per experiment", "## E3: stiffness sweep", "## MF: mean-field bulk modulus",
        "## C1: two-ball clumps", "Ensemble over packing and bond seeds",
        "## Windows and comparable rows", "## Verdicts changed since the previous report and why",
        "## Differences from the reference study, and why", "| D4-T2 | **", "| P4-V4 | **",
        "| R1-C1 | **", "(rule S1-V2: "})
    EXPECT_NE(md.find(text), std::string::npos) << "validation.md lacks: " << text;
  EXPECT_TRUE(fs::exists(dir / "out" / "img" / "mean_field.png"));
  EXPECT_TRUE(fs::exists(dir / "out" / "img" / "f1_local_s.png"));
  EXPECT_TRUE(fs::exists(dir / "out" / "store" / "manifest.json"));
  const std::string partial = read_text_file(dir / "out" / "validation_partial.md");
  for (const char* text : {"**the study is partial**", "Not run yet: none of its",
                           "| not run yet |", "## C1: two-ball clumps"})
    EXPECT_NE(partial.find(text), std::string::npos) << "validation_partial.md lacks: " << text;
}

}  // namespace
}  // namespace dem::e2e
