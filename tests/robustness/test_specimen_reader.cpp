// Issue 34 defects 1-2 and issue 33 defect 6: read_specimen checks every dataset's type,
// shape and length against the ball count and the wall names, validates the values, and
// checks the content hash `dem prepare` wrote; every refusal is std::invalid_argument
// (exit status 2) naming the file and the dataset.
#include <gtest/gtest.h>

#include <cstdio>

#include <cmath>
#include <limits>

#include "output/history_writer.hpp"
#include "output/specimen_file.hpp"
#include "robustness/robustness_common.hpp"

namespace dem::robustness {
namespace {

using H = HistoryWriter;

std::vector<double> column(const fs::path& p, const std::string& name) {
  return H::read_column(p.string(), name);
}

TEST(SpecimenReader, GoodSpecimenReadsWithItsBallsAndWalls) {
  const fs::path p = specimen_copy();
  const Specimen s = read_specimen(p.string());
  EXPECT_GT(s.balls.x.size(), 50u);
  EXPECT_EQ(s.balls.r.size(), s.balls.x.size());
  EXPECT_EQ(s.walls.size(), 3u);
}

// Defect 1: a wall dataset shorter than the wall names was read past its end (ASan:
// heap-buffer-overflow); every one of them is checked.
TEST(SpecimenReader, EveryShortWallDatasetIsRefusedByName) {
  for (const std::string name : {"walls/radius", "walls/height"}) {
    const fs::path p = specimen_copy();
    std::vector<double> v = column(p, name);
    v.pop_back();
    replace_dataset(p, name, v);
    expect_refused([&] { read_specimen(p.string()); },
                   {"specimen '" + p.string() + "'", name, "rows, expected 3"});
  }
  for (const std::string name : {"walls/normal", "walls/point"}) {
    const fs::path p = specimen_copy();
    std::vector<double> v = column(p, name);
    v.resize(v.size() - 3);
    replace_dataset(p, name, v, 3);
    expect_refused([&] { read_specimen(p.string()); },
                   {"specimen '" + p.string() + "'", name, "rows, expected 3"});
  }
  const fs::path p = specimen_copy();
  replace_dataset(p, "walls/active", std::vector<std::int64_t>{1, 1});
  expect_refused([&] { read_specimen(p.string()); }, {"walls/active", "rows, expected 3"});
}

TEST(SpecimenReader, ShortBallDatasetIsRefused) {
  const fs::path p = specimen_copy();
  std::vector<double> r = column(p, "balls/radius");
  r.pop_back();
  replace_dataset(p, "balls/radius", r);
  expect_refused([&] { read_specimen(p.string()); }, {p.string(), "balls/radius", "rows"});
}

// Issue 33 defect 6: the type error says "specimen" and both types, not "history".
TEST(SpecimenReader, FloatWallsActiveIsATypeErrorOfTheSpecimen) {
  const fs::path p = specimen_copy();
  replace_dataset(p, "walls/active", std::vector<double>{1, 1, 1});
  expect_refused(
      [&] { read_specimen(p.string()); },
      {"specimen '" + p.string() + "'", "dataset walls/active has type float", "expected integer"});
}

TEST(SpecimenReader, NonFinitePositionAndVelocityAreRefused) {
  const fs::path p = specimen_copy();
  std::vector<double> x = column(p, "balls/position");
  x[4] = std::numeric_limits<double>::quiet_NaN();
  replace_dataset(p, "balls/position", x, 3);
  expect_refused([&] { read_specimen(p.string()); }, {p.string(), "balls/position row 1"});
  const fs::path q = specimen_copy();
  std::vector<double> v = column(q, "balls/velocity");
  v[0] = std::numeric_limits<double>::infinity();
  replace_dataset(q, "balls/velocity", v, 3);
  expect_refused([&] { read_specimen(q.string()); }, {q.string(), "balls/velocity row 0"});
}

TEST(SpecimenReader, ZeroBallsAreRefused) {
  const fs::path p = specimen_copy();
  for (const char* name : {"balls/position", "balls/velocity", "balls/spin"})
    replace_dataset(p, name, std::vector<double>{}, 3);
  replace_dataset(p, "balls/radius", std::vector<double>{});
  expect_refused([&] { read_specimen(p.string()); }, {p.string(), "holds no ball"});
}

// A negative radius gave a negative mass (issue 33); 1.25e30 m is a corrupted value.
TEST(SpecimenReader, NegativeZeroAndAbsurdRadiiAreRefused) {
  for (const double bad : {-1e-3, 0.0, 1.25e30, std::numeric_limits<double>::quiet_NaN()}) {
    const fs::path p = specimen_copy();
    std::vector<double> r = column(p, "balls/radius");
    r[2] = bad;
    replace_dataset(p, "balls/radius", r);
    expect_refused([&] { read_specimen(p.string()); }, {p.string(), "balls/radius row 2"});
  }
}

TEST(SpecimenReader, BondDatasetsOfDifferentLengthsAreRefused) {
  const fs::path p = specimen_copy();
  replace_dataset(p, "bonds/ball_i", std::vector<std::int64_t>{0, 1});
  replace_dataset(p, "bonds/ball_j", std::vector<std::int64_t>{1});
  replace_dataset(p, "bonds/state", std::vector<std::int64_t>{1, 1});
  expect_refused([&] { read_specimen(p.string()); }, {p.string(), "bonds/ball_j has 1 rows"});
}

TEST(SpecimenReader, UnknownBondStateIsRefused) {
  const fs::path p = specimen_copy();
  replace_dataset(p, "bonds/ball_i", std::vector<std::int64_t>{0});
  replace_dataset(p, "bonds/ball_j", std::vector<std::int64_t>{1});
  replace_dataset(p, "bonds/state", std::vector<std::int64_t>{7});
  expect_refused([&] { read_specimen(p.string()); }, {p.string(), "bonds/state row 0", "got 7"});
}

TEST(SpecimenReader, BondBallIdOutOfRangeIsRefused) {
  const fs::path p = specimen_copy();
  replace_dataset(p, "bonds/ball_i", std::vector<std::int64_t>{0});
  replace_dataset(p, "bonds/ball_j", std::vector<std::int64_t>{1000000});
  replace_dataset(p, "bonds/state", std::vector<std::int64_t>{1});
  expect_refused([&] { read_specimen(p.string()); },
                 {p.string(), "bonds/ball_j row 0", "ball id 1000000 out of range"});
}

TEST(SpecimenReader, NonUnitWallNormalIsRefused) {
  const fs::path p = specimen_copy();
  std::vector<double> n = column(p, "walls/normal");
  n[2] = 2.0 * n[2] + 1.0;
  replace_dataset(p, "walls/normal", n, 3);
  expect_refused([&] { read_specimen(p.string()); }, {p.string(), "walls/normal row 0"});
}

// Defect 2: a value changed within its valid range is caught by the content hash.
TEST(SpecimenReader, ChangedValueFailsTheIntegrityCheck) {
  const fs::path p = specimen_copy();
  std::vector<double> x = column(p, "balls/position");
  x[0] += 1e-6;
  replace_dataset(p, "balls/position", x, 3);
  expect_refused([&] { read_specimen(p.string()); }, {p.string(), "integrity check failed"});
}

TEST(SpecimenReader, MissingContentHashIsRefused) {
  const fs::path p = specimen_copy();
  delete_attribute(p, "content_hash");
  expect_refused([&] { read_specimen(p.string()); }, {p.string(), "content_hash"});
}

TEST(SpecimenReader, MissingDatasetAndNonHdf5FileAreRefused) {
  const fs::path p = specimen_copy();
  const hid_t file = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  H5Ldelete(file, "balls/spin", H5P_DEFAULT);
  H5Fclose(file);
  expect_refused([&] { read_specimen(p.string()); }, {p.string(), "no dataset balls/spin"});
  const fs::path text = p.parent_path() / "not.h5";
  dem::test::write_text_file(text, "not an HDF5 file");
  expect_refused([&] { read_specimen(text.string()); }, {text.string(), "not a readable HDF5"});
}

// Fuzz-pass findings: HDF5's own errors on a damaged file reached the caller as
// std::runtime_error (exit 1, not a specimen error), and a flipped byte of a variable-length
// string attribute or of an unchecksummed header crashed or hung libhdf5. A truncated file is
// refused as a specimen error; every 41st byte flipped in turn is refused (or, where it hit
// an unused byte, read back unchanged), never a crash or another error.
TEST(SpecimenReader, TruncatedAndByteFlippedFilesAreSpecimenErrors) {
  const fs::path p = specimen_copy();
  const std::string good = dem::test::read_text_file(p);
  const Specimen seed = read_specimen(p.string());
  dem::test::write_text_file(p, good.substr(0, good.size() / 2));
  expect_refused([&] { read_specimen(p.string()); }, {"specimen '" + p.string() + "'"});
  int refused = 0, unchanged = 0;
  for (std::size_t at = 0; at < good.size(); at += 41) {
    std::string bad = good;
    bad[at] = static_cast<char>(bad[at] ^ 0x5a);
    dem::test::write_text_file(p, bad);
    try {
      const Specimen s = read_specimen(p.string());
      EXPECT_EQ(s.balls.x, seed.balls.x) << "byte " << at;
      EXPECT_EQ(s.scene, seed.scene) << "byte " << at;
      ++unchanged;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind("specimen '", 0), 0u)
          << "byte " << at << ": " << e.what();
      ++refused;
    }
  }
  EXPECT_GT(refused, 0);
  std::printf("byte flips: %d refused, %d read back unchanged\n", refused, unchanged);
}

// Defect 3: a bad specimen given to an existing run directory exits 2 and leaves every
// file of the earlier run as it was (it cut history.h5 to one row and kept the old summary).
TEST(SpecimenReader, BadSpecimenLeavesAnExistingRunDirectoryUntouched) {
  const fs::path p = specimen_copy();
  const fs::path run = p.parent_path() / "goodrun";
  // (The smoke pack keeps overlaps of 0.3 radii, where the overlap guard stops: off here.)
  const std::vector<std::string> scene{e2e::compress_smoke(),
                                       "--threads",
                                       "1",
                                       "--set",
                                       "run.steps=50",
                                       "--set",
                                       "run.history_every=10",
                                       "--set",
                                       "run.max_overlap=0"};
  std::vector<std::string> args{"run", "--specimen", p.string(), "--out", run.string()};
  args.insert(args.end(), scene.begin(), scene.end());
  ASSERT_EQ(run_dem(args).status, 0);
  const std::string history = dem::test::read_text_file(run / "history.h5");
  const std::string summary = dem::test::read_text_file(run / "summary.json");
  std::vector<double> v = column(p, "balls/velocity");
  v[5] = std::numeric_limits<double>::quiet_NaN();
  replace_dataset(p, "balls/velocity", v, 3);
  const DemResult r = run_dem(args);
  EXPECT_EQ(r.status, 2) << r.describe();
  EXPECT_NE(r.err.find("specimen '" + p.string() + "'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("balls/velocity"), std::string::npos) << r.err;
  EXPECT_EQ(dem::test::read_text_file(run / "history.h5"), history);
  EXPECT_EQ(dem::test::read_text_file(run / "summary.json"), summary);
}

}  // namespace
}  // namespace dem::robustness
