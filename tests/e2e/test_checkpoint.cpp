// Checkpoint and restart (`dem run --checkpoint-every`, SIGINT, `dem run --resume`): a run
// continued from a checkpoint is the uninterrupted run, bit for bit, in its history and in
// its final state; the triaxial smoke scene exercises servo walls, bonds and gauges. A stop
// signal before the main stage ends the process at once.
#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <thread>

#include "e2e/e2e_common.hpp"
#include "e2e/h5_compare.hpp"

namespace dem::e2e {
namespace {

std::string triaxial_smoke() { return (configs_dir() / "smoke" / "t1_smoke.toml").string(); }

std::vector<std::string> run_args(const fs::path& out, std::int64_t steps) {
  return {"run",       triaxial_smoke(),
          "--out",     out.string(),
          "--set",     "run.time=0",
          "--set",     "run.steps=" + std::to_string(steps),
          "--threads", "1"};
}

// The checkpoint datasets that hold wall times, not state.
const std::vector<std::string> kWallTimes = {"run/reals"};

// A run of 2n steps against one of n steps extended to 2n with --resume (snapshots every
// 1000 steps): the same history, break log, final state, snapshot series and results.
void expect_extension_is_the_run_in_one_go(const fs::path& dir, std::int64_t n) {
  const std::vector<std::string> snapshots = {"--set", "run.snapshot_every=1000"};
  std::vector<std::string> whole = run_args(dir / "whole", 2 * n);
  whole.insert(whole.end(), {"--checkpoint-every", std::to_string(2 * n)});
  whole.insert(whole.end(), snapshots.begin(), snapshots.end());
  const DemResult a = run_dem(whole);
  ASSERT_EQ(a.status, 0) << a.describe();
  std::vector<std::string> half = run_args(dir / "halves", n);
  half.insert(half.end(), {"--checkpoint-every", std::to_string(n)});
  half.insert(half.end(), snapshots.begin(), snapshots.end());
  const DemResult b = run_dem(half);
  ASSERT_EQ(b.status, 0) << b.describe();
  EXPECT_EQ(json_number(read_text_file(dir / "halves" / "summary.json"), "n_steps"), n);
  // Extended by N steps, on two threads this time: results do not depend on the count.
  const DemResult c = run_dem({"run", "--resume", (dir / "halves").string(), "--set",
                               "run.steps=" + std::to_string(2 * n), "--threads", "2"});
  ASSERT_EQ(c.status, 0) << c.describe();
  EXPECT_NE(c.out.find("resuming"), std::string::npos) << c.out;
  const std::string s = read_text_file(dir / "halves" / "summary.json");
  EXPECT_EQ(json_number(s, "n_steps"), 2 * n);
  EXPECT_EQ(json_string(s, "resumed"), "true");
  expect_same_datasets(dir / "whole" / "history.h5", dir / "halves" / "history.h5", "history");
  expect_same_datasets(dir / "whole" / "breaks.h5", dir / "halves" / "breaks.h5", "breaks");
  expect_same_datasets(dir / "whole" / "checkpoint.h5", dir / "halves" / "checkpoint.h5",
                       "final state", kWallTimes);
  EXPECT_EQ(read_text_file(dir / "whole" / "snapshots.xdmf"),
            read_text_file(dir / "halves" / "snapshots.xdmf"));
  // (`results` is the summary's last member: the text from it on.)
  EXPECT_EQ(member(read_text_file(dir / "whole" / "summary.json"), "results"),
            member(s, "results"));
}

TEST(Checkpoint, RunOfNStepsResumedForNMoreIsTheRunOfTwoN) {
  expect_extension_is_the_run_in_one_go(test_dir(), 1500);  // N on the history schedule (50)
}

// N = 1525 is off the schedule: the first run's record at its last step is not one the run
// in one go takes, and the extension must not keep it (nor its end snapshot).
TEST(Checkpoint, RunEndingOffTheHistoryScheduleExtendsToTheRunInOneGo) {
  expect_extension_is_the_run_in_one_go(test_dir(), 1525);
}

// run.max_distortional_strain (SPEC 8, Eq. 5.18) ends the run at the first history record
// whose |E| reaches it, with the records of the run without the stop up to there; resumed
// with the stop off (a key --resume may change), it is that run in one go.
TEST(Checkpoint, DistortionalStrainStopEndsAtTheFirstRecordReachingItAndResumesPastIt) {
  const fs::path dir = test_dir();
  const std::int64_t steps = 3000;
  ASSERT_EQ(run_dem(run_args(dir / "whole", steps)).status, 0);
  const std::string whole_h5 = (dir / "whole" / "history.h5").string();
  const std::vector<double> E = HistoryWriter::read_column(whole_h5, "distortional_strain");
  ASSERT_GT(E.size(), 20u);
  // The limit: halfway between a record's |E| and the largest before it, in the second half.
  std::size_t k = E.size() / 2;
  double before = 0;
  for (std::size_t i = 0; i < k; ++i) before = std::max(before, std::abs(E[i]));
  while (k < E.size() && std::abs(E[k]) <= before) before = std::max(before, std::abs(E[k++]));
  ASSERT_LT(k, E.size()) << "|E| does not grow in the second half of the run";
  const double limit = 0.5 * (before + std::abs(E[k]));
  ASSERT_GT(limit, 1e-5);
  std::vector<std::string> args = run_args(dir / "stopped", steps);
  char value[64];
  std::snprintf(value, sizeof value, "run.max_distortional_strain=%.17g", limit);
  args.insert(args.end(), {"--set", value, "--checkpoint-every", std::to_string(steps)});
  const DemResult r = run_dem(args);
  ASSERT_EQ(r.status, 0) << r.describe();
  const std::string s = read_text_file(dir / "stopped" / "summary.json");
  EXPECT_EQ(json_string(s, "stop_reason").rfind("|distortional strain| >= ", 0), 0u)
      << json_string(s, "stop_reason");
  const std::string stopped_h5 = (dir / "stopped" / "history.h5").string();
  const std::vector<double> e = HistoryWriter::read_column(stopped_h5, "distortional_strain");
  ASSERT_EQ(e.size(), k + 1);
  for (std::size_t i = 0; i <= k; ++i) EXPECT_EQ(e[i], E[i]) << "record " << i;
  EXPECT_EQ(json_number(s, "n_steps"), 50.0 * static_cast<double>(k));  // history_every = 50
  const DemResult c = run_dem({"run", "--resume", (dir / "stopped").string(), "--set",
                               "run.max_distortional_strain=0", "--threads", "2"});
  ASSERT_EQ(c.status, 0) << c.describe();
  expect_same_datasets(dir / "whole" / "history.h5", dir / "stopped" / "history.h5", "history");
  EXPECT_EQ(member(read_text_file(dir / "whole" / "summary.json"), "results"),
            member(read_text_file(dir / "stopped" / "summary.json"), "results"));
}

// Waits until the child has printed its first main-stage progress line (after 2 s of
// stage), then sends SIGINT.
void interrupt_in_main_stage(pid_t pid, const fs::path& stdout_file) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < give_up) {
    if (read_text_file(stdout_file).find("main stage: t =") != std::string::npos) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ::kill(pid, SIGINT);
}

TEST(Checkpoint, SigintLeavesAReadableCheckpointAndHistoryAndResumesToTheSameResult) {
  const fs::path dir = test_dir();
  const fs::path out = dir / "interrupted";
  const DemResult r = run_dem(run_args(out, 100000000), {}, interrupt_in_main_stage);
  ASSERT_EQ(r.status, 130) << r.describe();
  EXPECT_NE(r.err.find("interrupted by SIGINT"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--resume"), std::string::npos) << r.err;
  const std::string s = read_text_file(out / "summary.json");
  EXPECT_EQ(json_string(s, "status"), "interrupted");
  const double steps = json_number(s, "n_steps");
  ASSERT_GT(steps, 0);
  // Readable: the history's rows so far and the checkpoint's state.
  const std::vector<double> t = HistoryWriter::read_column((out / "history.h5").string(), "time");
  EXPECT_GT(t.size(), 1u);
  const std::string checkpoint = (out / "checkpoint.h5").string();
  EXPECT_EQ(HistoryWriter::read_column(checkpoint, "balls/radius").size(),
            static_cast<std::size_t>(json_number(s, "n_particles")));
  EXPECT_EQ(HistoryWriter::read_int_column(checkpoint, "stage/ints").at(0), steps);   // done
  EXPECT_EQ(HistoryWriter::read_int_column(checkpoint, "run/ints").at(0), t.size());  // rows
  const std::int64_t total = static_cast<std::int64_t>(steps) + 1000;
  const DemResult resumed = run_dem({"run", "--resume", out.string(), "--set",
                                     "run.steps=" + std::to_string(total), "--threads", "1"});
  ASSERT_EQ(resumed.status, 0) << resumed.describe();
  const DemResult reference = run_dem(run_args(dir / "reference", total));
  ASSERT_EQ(reference.status, 0) << reference.describe();
  expect_same_datasets(dir / "reference" / "history.h5", out / "history.h5", "history");
  const std::string a = read_text_file(dir / "reference" / "summary.json");
  const std::string b = read_text_file(out / "summary.json");
  EXPECT_EQ(json_raw(a, "results"), json_raw(b, "results"));
  EXPECT_EQ(json_string(b, "status"), "finished");
}

// The summary of an interrupted run says where it stopped: its simulated time, axial strain
// and timestep are those of the run of as many steps in one go (they read 0 before).
TEST(Checkpoint, InterruptedRunSummaryHoldsTheTimeAndStrainWhereItStopped) {
  const fs::path dir = test_dir();
  const DemResult r =
      run_dem(run_args(dir / "interrupted", 100000000), {}, interrupt_in_main_stage);
  ASSERT_EQ(r.status, 130) << r.describe();
  const std::string s = read_text_file(dir / "interrupted" / "summary.json");
  const auto steps = static_cast<std::int64_t>(json_number(s, "n_steps"));
  ASSERT_GT(steps, 0);
  ASSERT_EQ(run_dem(run_args(dir / "in_one_go", steps)).status, 0);
  const std::string t = read_text_file(dir / "in_one_go" / "summary.json");
  EXPECT_GT(json_number(s, "simulated_time_s"), 0.0);
  EXPECT_EQ(json_number(s, "simulated_time_s"), json_number(t, "simulated_time_s"));
  EXPECT_NE(json_number(member(s, "results"), "axial_strain"), 0.0);
  EXPECT_EQ(json_number(member(s, "results"), "axial_strain"),
            json_number(member(t, "results"), "axial_strain"));
  EXPECT_EQ(json_raw(s, "timestep"), json_raw(t, "timestep"));
}

// Before the main stage there is nothing to checkpoint, and a preparation can take an hour:
// SIGTERM during it ends the process at once (the signal's default action), with no summary.
TEST(Checkpoint, SigtermDuringPreparationEndsTheRunAtOnce) {
  const fs::path out = test_dir() / "prep";
  std::chrono::steady_clock::time_point sent;
  const DemResult r = run_dem(
      {"run", (configs_dir() / "experiments" / "e1_n1000.toml").string(), "--out", out.string(),
       "--threads", "1"},
      {}, [&](pid_t pid, const fs::path& stdout_file) {
        const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(120);
        while (std::chrono::steady_clock::now() < give_up &&
               read_text_file(stdout_file).find("preparing the specimen") == std::string::npos)
          std::this_thread::sleep_for(std::chrono::milliseconds(20));
        sent = std::chrono::steady_clock::now();
        ::kill(pid, SIGTERM);
      });
  const double after_signal =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
  EXPECT_EQ(r.status, 128 + SIGTERM) << r.describe();
  EXPECT_NE(r.out.find("preparing the specimen"), std::string::npos) << r.describe();
  EXPECT_LT(after_signal, 10.0) << "the preparation of this scene takes about a minute";
  EXPECT_FALSE(fs::exists(out / "summary.json"));
}

TEST(Checkpoint, BadFlagsAreRefusedBeforeAnyOutput) {
  const fs::path dir = test_dir();
  const DemResult every = run_dem(
      {"run", triaxial_smoke(), "--out", (dir / "a").string(), "--checkpoint-every", "ten"});
  EXPECT_EQ(every.status, 2) << every.describe();
  EXPECT_NE(every.err.find("--checkpoint-every"), std::string::npos) << every.err;
  EXPECT_NE(every.err.find("600s"), std::string::npos) << every.err;
  EXPECT_FALSE(fs::exists(dir / "a"));
  fs::create_directories(dir / "empty");
  const DemResult none = run_dem({"run", "--resume", (dir / "empty").string()});
  EXPECT_EQ(none.status, 2) << none.describe();
  EXPECT_NE(none.err.find("no checkpoint.h5"), std::string::npos) << none.err;
  ASSERT_EQ(run_dem({"run", triaxial_smoke(), "--out", (dir / "b").string(), "--set", "run.time=0",
                     "--set", "run.steps=200", "--checkpoint-every", "100"})
                .status,
            0);
  const DemResult changed =
      run_dem({"run", "--resume", (dir / "b").string(), "--set", "material.kn=1e7"});
  EXPECT_EQ(changed.status, 2) << changed.describe();
  EXPECT_NE(changed.err.find("material.kn"), std::string::npos) << changed.err;
  EXPECT_NE(changed.err.find("run.steps"), std::string::npos) << changed.err;
  const DemResult scene = run_dem({"run", triaxial_smoke(), "--resume", (dir / "b").string()});
  EXPECT_EQ(scene.status, 2) << scene.describe();
}

// A damaged checkpoint is refused with a message naming it, and the run directory is left
// as it was (history included).
TEST(Checkpoint, TruncatedOrCorruptedCheckpointIsAClearErrorAndChangesNothing) {
  const fs::path dir = test_dir();
  const fs::path good = dir / "good";
  std::vector<std::string> args = run_args(good, 300);
  args.insert(args.end(), {"--checkpoint-every", "100"});
  ASSERT_EQ(run_dem(args).status, 0);
  const std::string bytes = read_text_file(good / "checkpoint.h5");
  // One bit of the first ball radius flipped where it lies in the file.
  const double r0 =
      HistoryWriter::read_column((good / "checkpoint.h5").string(), "balls/radius")[0];
  std::string pattern(sizeof r0, '\0');
  std::memcpy(pattern.data(), &r0, sizeof r0);
  const auto at = bytes.find(pattern);
  ASSERT_NE(at, std::string::npos);
  std::string flipped = bytes;
  flipped[at + 3] = static_cast<char>(flipped[at + 3] ^ 0x10);
  const std::vector<std::pair<std::string, std::string>> damaged = {
      {"truncated", bytes.substr(0, bytes.size() / 2)}, {"flipped", flipped}, {"empty", ""}};
  for (const auto& [name, content] : damaged) {
    const fs::path run = dir / name;
    fs::copy(good, run, fs::copy_options::recursive);
    write_text_file(run / "checkpoint.h5", content);
    const std::string history = read_text_file(run / "history.h5");
    const DemResult r = run_dem({"run", "--resume", run.string()});
    EXPECT_EQ(r.status, 2) << name << ": " << r.describe();
    EXPECT_NE(r.err.find("checkpoint.h5 is unreadable"), std::string::npos)
        << name << ": " << r.err;
    EXPECT_EQ(read_text_file(run / "history.h5"), history) << name;
  }
}

}  // namespace
}  // namespace dem::e2e
