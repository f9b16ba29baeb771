// Placed balls (docs/ball-files.md): `dem run` on scenes whose balls are [[ball]] tables or
// a ball file (CSV, HDF5) starts from exactly those balls (no packing): the same balls give
// bit-identical histories whichever way they are given, a fixed ball never moves, a free
// ball keeps its spin, and the snapshots carry the spins and numeric time/step attributes.
// Bad ball files exit 2 with the file, line (or dataset) and column named, nothing written.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "e2e/e2e_common.hpp"
#include "e2e/h5_compare.hpp"
#include "output/history_writer.hpp"
#include "output/table_file.hpp"

namespace dem::e2e {
namespace {

using dem::HistoryWriter;

std::string tables_scene() { return (configs_dir() / "smoke" / "balls_tables.toml").string(); }
std::string csv_scene() { return (configs_dir() / "smoke" / "balls_csv.toml").string(); }

// The last snapshot of a run directory.
std::string last_snapshot(const fs::path& out) {
  std::string last;
  for (const auto& e : fs::directory_iterator(out / "snapshots"))
    if (e.path().extension() == ".h5" && e.path().string() > last) last = e.path().string();
  return last;
}

TEST(PlacedBalls, BallTablesAndCsvFileRunTheSameBallsBitIdentically) {
  const fs::path dir = test_dir();
  std::vector<fs::path> outs;
  for (const std::string& scene : {tables_scene(), csv_scene()}) {
    const fs::path out = dir / fs::path(scene).stem();
    const DemResult r = run_dem({"run", scene, "--out", out.string(), "--threads", "1", "--set",
                                 "run.snapshot_every=1000"});
    ASSERT_EQ(r.status, 0) << r.describe();
    const std::string s = read_text_file(out / "summary.json");
    EXPECT_EQ(json_number(s, "n_particles"), 5) << s;
    outs.push_back(out);
  }
  expect_same_datasets(outs[0] / "history.h5", outs[1] / "history.h5", "[[ball]] vs CSV");

  const std::string snap = last_snapshot(outs[0]);
  ASSERT_FALSE(snap.empty());
  const std::vector<double> x = HistoryWriter::read_column(snap, "balls/position");
  const std::vector<double> v = HistoryWriter::read_column(snap, "balls/velocity");
  const std::vector<double> w = HistoryWriter::read_column(snap, "balls/spin");
  ASSERT_EQ(x.size(), 15u);
  ASSERT_EQ(w.size(), 15u);
  // Ball 4 is fixed: exactly where it was placed, although ball 3 bounced off it.
  EXPECT_EQ(x[12], 0.0);
  EXPECT_EQ(x[13], -1.0e-2);
  EXPECT_EQ(x[14], 0.0);
  EXPECT_GT(v[10], 0.0) << "ball 3 did not rebound from the fixed ball";
  // Head-on pair (elastic, linear law): they rebound with the speed they met at.
  EXPECT_NEAR(v[0], -0.05, 0.05 * 1e-3);
  EXPECT_NEAR(v[3], 0.05, 0.05 * 1e-3);
  // Ball 2 touches nothing and there is no damping: its spin is as given.
  EXPECT_EQ(w[8], 50.0);
  // Numeric snapshot attributes: the run ends at step 3000.
  EXPECT_EQ(HistoryWriter::read_int_attribute(snap, "step"), 3000);
  EXPECT_GT(HistoryWriter::read_double_attribute(snap, "time"), 0.0);
}

TEST(PlacedBalls, HdfBallFileInTheSpecimenLayoutRuns) {
  const fs::path dir = test_dir();
  {
    TableFile f((dir / "balls.h5").string());
    f.write("balls/position", "m", std::vector<double>{-1.1e-3, 0, 0, 1.1e-3, 0, 0}, 3);
    f.write("balls/radius", "m", std::vector<double>{1e-3, 1e-3});
    f.write("balls/velocity", "m/s", std::vector<double>{0.05, 0, 0, -0.05, 0, 0}, 3);
    f.write_int("balls/fixed", "1", std::vector<std::int64_t>{0, 0});
    f.close();
  }
  const std::string scene = (dir / "scene.toml").string();
  write_text_file(scene, replace_once(read_text_file(csv_scene()), "file = \"balls_csv.csv\"",
                                      "file = \"balls.h5\""));
  const fs::path out = dir / "out";
  const DemResult r = run_dem({"run", scene, "--out", out.string(), "--threads", "1"});
  ASSERT_EQ(r.status, 0) << r.describe();
  EXPECT_EQ(json_number(read_text_file(out / "summary.json"), "n_particles"), 2);
}

struct BadBalls {
  const char* tag;
  const char* csv;    // the ball file's text ("" : the [[ball]] case uses `toml` instead)
  const char* toml;   // text added to the [[ball]] smoke scene (when csv is "")
  const char* where;  // what the message must name
};

void PrintTo(const BadBalls& c, std::ostream* os) { *os << c.tag; }

const BadBalls kBadBalls[] = {
    {"NoRadiusColumn", "x,y,z\n0,0,0\n", "", "line 1 (header): expected the columns x, y, z"},
    {"UnknownColumn", "x,y,z,radius,vz,speed\n", "", "line 1 (header): expected column names"},
    {"DuplicateColumn", "x,y,z,radius,x\n", "", "line 1 (header): expected each column once"},
    {"HalfVelocity", "x,y,z,radius,vx,vy\n", "", "line 1 (header): expected all or none of vx"},
    {"NotANumber", "x,y,z,radius\n0,0,0,1e-3\n0,0,abc,1e-3\n", "", "line 3, z: expected a number"},
    {"TrailingUnit", "x,y,z,radius\n0,0,0,1mm\n", "", "line 2, radius: expected a number"},
    {"NegativeRadius", "x,y,z,radius\n# a comment\n0,0,0,-1e-3\n", "",
     "line 3, radius: expected a number > 0"},
    {"NanVelocity", "x,y,z,radius,vx,vy,vz\n0,0,0,1e-3,nan,0,0\n", "",
     "line 2, velocity: expected finite numbers"},
    {"ShortRow", "x,y,z,radius\n0,0,1e-3\n", "", "line 2: expected 4 comma-separated values"},
    {"BadFixed", "x,y,z,radius,fixed\n0,0,0,1e-3,yes\n", "", "line 2, fixed: expected 0, 1"},
    {"FixedButMoving", "x,y,z,radius,vx,vy,vz,fixed\n0,0,0,1e-3,1,0,0,1\n", "",
     "line 2, fixed: expected velocity and spin 0"},
    {"NoBalls", "x,y,z,radius\n", "", "expected at least one ball"},
    {"Empty", "", "", "expected a header line"},
    {"TableNegativeRadius", nullptr, "\n[[ball]]\nposition = [0.0, 0.0, 0.05]\nradius = -1.0\n",
     "ball[5].radius: expected a number > 0"},
    {"TableNoPosition", nullptr, "\n[[ball]]\nradius = 1.0e-3\n",
     "ball[5].position: expected an array of 3 finite numbers"},
    {"TableUnknownKey", nullptr, "\n[[ball]]\nposition = [0.0, 0.0, 0.05]\nmass = 1.0\n",
     "ball[5].mass"},
    {"TableBesidePack", nullptr, "\n[pack]\nporosity = 0.4\n",
     "pack: expected no [pack] table beside [[ball]] tables"},
};

class BadBallsTest : public ::testing::TestWithParam<BadBalls> {};

TEST_P(BadBallsTest, RunExitsTwoNamingTheFileAndCreatesNoOutput) {
  const BadBalls& c = GetParam();
  const fs::path dir = test_dir();
  std::string scene, named;
  if (c.csv) {
    named = (dir / "balls.csv").string();
    write_text_file(named, c.csv);
    scene = (dir / "scene.toml").string();
    write_text_file(scene, replace_once(read_text_file(csv_scene()), "file = \"balls_csv.csv\"",
                                        "file = \"balls.csv\""));
  } else {
    scene = named = (dir / "scene.toml").string();
    write_text_file(scene, read_text_file(tables_scene()) + c.toml);
  }
  const fs::path out = dir / "out";
  const DemResult r = run_dem({"run", scene, "--out", out.string()});
  EXPECT_EQ(r.status, 2) << r.describe();
  EXPECT_NE(r.err.find(named + ": "), std::string::npos) << "stderr does not name " << named << "\n"
                                                         << r.describe();
  EXPECT_NE(r.err.find(c.where), std::string::npos) << r.describe();
  EXPECT_FALSE(fs::exists(out)) << "the output directory exists after a ball-file error";
}

INSTANTIATE_TEST_SUITE_P(E2E, BadBallsTest, ::testing::ValuesIn(kBadBalls),
                         [](const auto& info) { return std::string(info.param.tag); });

TEST(PlacedBalls, MissingBallFileExitsTwo) {
  const fs::path dir = test_dir();
  const std::string scene = (dir / "scene.toml").string();
  write_text_file(scene, replace_once(read_text_file(csv_scene()), "file = \"balls_csv.csv\"",
                                      "file = \"none.csv\""));
  const fs::path out = dir / "out";
  const DemResult r = run_dem({"run", scene, "--out", out.string()});
  EXPECT_EQ(r.status, 2) << r.describe();
  EXPECT_NE(r.err.find((dir / "none.csv").string() + ": expected a ball file (pack.file), got no "
                                                     "such file"),
            std::string::npos)
      << r.describe();
  EXPECT_FALSE(fs::exists(out));
}

TEST(PlacedBalls, BadHdfBallFileNamesTheDatasetAndRow) {
  const fs::path dir = test_dir();
  {
    TableFile f((dir / "balls.h5").string());
    f.write("balls/position", "m", std::vector<double>{0, 0, 0, 1, 0, 0}, 3);
    f.write("balls/radius", "m", std::vector<double>{1e-3, -1e-3});
    f.close();
  }
  {
    TableFile f((dir / "short.h5").string());
    f.write("balls/position", "m", std::vector<double>{0, 0, 0}, 3);
    f.write("balls/radius", "m", std::vector<double>{1e-3, 1e-3});
    f.close();
  }
  {
    TableFile f((dir / "intradius.h5").string());
    f.write("balls/position", "m", std::vector<double>{0, 0, 0}, 3);
    f.write_int("balls/radius", "m", std::vector<std::int64_t>{1});
    f.close();
  }
  write_text_file(dir / "notes.h5", "not an HDF5 file\n");
  const std::pair<const char*, const char*> cases[] = {
      {"balls.h5", "balls row 1, radius: expected a number > 0 (m), got -0.001"},
      {"short.h5", "balls/position: expected 6 values (2 balls x 3), got 3"},
      {"intradius.h5", "balls/radius: expected a float (double) dataset"},
      {"notes.h5", "expected an HDF5 ball file"},
  };
  for (const auto& [file, where] : cases) {
    const std::string scene = (dir / "scene.toml").string();
    write_text_file(scene, replace_once(read_text_file(csv_scene()), "file = \"balls_csv.csv\"",
                                        std::string("file = \"") + file + "\""));
    const fs::path out = dir / "out";
    const DemResult r = run_dem({"run", scene, "--out", out.string()});
    EXPECT_EQ(r.status, 2) << file << "\n" << r.describe();
    EXPECT_NE(r.err.find((dir / file).string() + ": "), std::string::npos) << r.describe();
    EXPECT_NE(r.err.find(where), std::string::npos) << r.describe();
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST(PlacedBalls, ShowPrintsTheBallTablesAndTheAbsoluteBallFile) {
  const DemResult t = run_dem({"show", tables_scene()});
  ASSERT_EQ(t.status, 0) << t.describe();
  EXPECT_NE(t.out.find("[[ball]]"), std::string::npos) << t.out;
  EXPECT_EQ(t.out.find("[pack]"), std::string::npos) << t.out;
  const DemResult c = run_dem({"show", csv_scene()});
  ASSERT_EQ(c.status, 0) << c.describe();
  const std::string csv = (configs_dir() / "smoke" / "balls_csv.csv").lexically_normal().string();
  EXPECT_NE(c.out.find("file = \"" + csv + "\""), std::string::npos) << c.out;
  EXPECT_EQ(c.out.find("[[ball]]"), std::string::npos) << c.out;
}

}  // namespace
}  // namespace dem::e2e
