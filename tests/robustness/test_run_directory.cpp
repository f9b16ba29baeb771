// Issue 34 defects 4 and 8: a run claims its output directory before any work (checked to
// be a writable directory, exit 2 otherwise) and holds an exclusive lock on it for its
// lifetime, so a second run into the same directory is refused instead of mixing outputs.
#include <gtest/gtest.h>
#include <unistd.h>

#include "output/run_directory.hpp"
#include "robustness/robustness_common.hpp"

namespace dem::robustness {
namespace {

TEST(RunDirectory, SecondLockOfADirectoryIsRefusedAndFreedWithTheFirst) {
  const fs::path dir = e2e::test_dir() / "d";
  {
    const RunDirectoryLock first(dir.string());
    expect_refused([&] { RunDirectoryLock second(dir.string()); },
                   {dir.string(), "in use by another dem run", "pid " + std::to_string(getpid())});
  }
  const RunDirectoryLock again(dir.string());  // released with the first
}

// A refused run leaves no directory it created itself.
TEST(RunDirectory, ALockThatCreatedAnEmptyDirectoryRemovesIt) {
  const fs::path dir = e2e::test_dir() / "new";
  { const RunDirectoryLock lock(dir.string()); }
  EXPECT_FALSE(fs::exists(dir));
}

// Defect 4: two runs into one directory both exited 0 and left a mix of their outputs.
TEST(RunDirectory, RunIntoALockedDirectoryIsRefusedAndTouchesNothing) {
  const fs::path dir = e2e::test_dir() / "run";
  const RunDirectoryLock held(dir.string());  // as a running `dem run` holds it
  const DemResult r = run_dem({"run", e2e::compress_smoke(), "--out", dir.string(), "--threads",
                               "1", "--set", "run.steps=20"});
  EXPECT_EQ(r.status, 2) << r.describe();
  EXPECT_NE(r.err.find("in use by another dem run (pid " + std::to_string(getpid()) + ")"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "history.h5"));
  EXPECT_FALSE(fs::exists(dir / "scene.toml"));
  const DemResult p = run_dem({"prepare", e2e::compress_smoke(), "--out", dir.string()});
  EXPECT_EQ(p.status, 2) << p.describe();
  EXPECT_NE(p.err.find("in use"), std::string::npos) << p.err;
}

// The lock covers --resume too: a run going on in a directory another run holds is refused.
TEST(RunDirectory, ResumeIntoALockedDirectoryIsRefused) {
  const fs::path dir = e2e::test_dir() / "run";
  ASSERT_EQ(run_dem({"run", e2e::compress_smoke(), "--out", dir.string(), "--threads", "1", "--set",
                     "run.steps=40", "--checkpoint-every", "20"})
                .status,
            0);
  const std::string summary = dem::test::read_text_file(dir / "summary.json");
  const RunDirectoryLock held(dir.string());
  const DemResult r = run_dem({"run", "--resume", dir.string(), "--set", "run.steps=60"});
  EXPECT_EQ(r.status, 2) << r.describe();
  EXPECT_NE(r.err.find("in use"), std::string::npos) << r.err;
  EXPECT_EQ(dem::test::read_text_file(dir / "summary.json"), summary);
}

// Defect 8: an --out that is a file, or below a file, was found after packing (exit 1).
TEST(RunDirectory, OutThatIsNotAWritableDirectoryIsRefusedBeforeAnyWork) {
  const fs::path dir = e2e::test_dir();
  dem::test::write_text_file(dir / "file", "not a directory");
  for (const fs::path& out : {dir / "file", dir / "file" / "sub"}) {
    const DemResult r = run_dem({"run", e2e::compress_smoke(), "--out", out.string()});
    EXPECT_EQ(r.status, 2) << r.describe();
    EXPECT_NE(r.err.find("run directory '" + out.string() + "'"), std::string::npos) << r.err;
    EXPECT_EQ(r.out.find("pack"), std::string::npos) << "packed before the check:\n" << r.out;
    const DemResult p = run_dem({"prepare", e2e::compress_smoke(), "--out", out.string()});
    EXPECT_EQ(p.status, 2) << p.describe();
  }
  EXPECT_EQ(dem::test::read_text_file(dir / "file"), "not a directory");
}

}  // namespace
}  // namespace dem::robustness
