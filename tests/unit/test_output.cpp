// Output layer: history.h5 (read back with the helpers and checked raw with the HDF5 C API),
// the JSON writer behind summary.json, and the run directory.
#include <fcntl.h>
#include <hdf5.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "output/history_writer.hpp"
#include "output/json.hpp"
#include "output/run_directory.hpp"

namespace {

namespace fs = std::filesystem;
using dem::HistoryWriter;
using dem::JsonValue;

class OutputTest : public ::testing::Test {
 protected:
  void SetUp() override {
#ifdef DEM_TEST_TMP
    const fs::path base = DEM_TEST_TMP;
#else
    const fs::path base = fs::temp_directory_path() / "dem-test-tmp";
#endif
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = base / (std::string("output-") + info->test_suite_name() + "-" + info->name() + "-" +
                   std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(dir_, ec);
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

std::vector<std::uint64_t> bits(const std::vector<double>& v) {
  std::vector<std::uint64_t> out;
  for (const double d : v) out.push_back(std::bit_cast<std::uint64_t>(d));
  return out;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// What the raw C API says about one dataset.
struct RawDataset {
  std::vector<hsize_t> dims, max_dims, chunk;
  bool chunked = false;
  H5T_class_t type_class = H5T_NO_CLASS;
  std::size_t type_size = 0;
  bool has_units = false;
};

RawDataset inspect_raw(const std::string& path, const std::string& name) {
  RawDataset r;
  // H5P_DEFAULT as a third-party reader (h5py, h5dump) would open it.
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0) << path;
  const hid_t ds = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
  EXPECT_GE(ds, 0) << name;
  const hid_t space = H5Dget_space(ds);
  const int rank = H5Sget_simple_extent_ndims(space);
  r.dims.resize(rank);
  r.max_dims.resize(rank);
  r.chunk.resize(rank);
  H5Sget_simple_extent_dims(space, r.dims.data(), r.max_dims.data());
  const hid_t dcpl = H5Dget_create_plist(ds);
  r.chunked = H5Pget_layout(dcpl) == H5D_CHUNKED;
  if (r.chunked) H5Pget_chunk(dcpl, rank, r.chunk.data());
  const hid_t type = H5Dget_type(ds);
  r.type_class = H5Tget_class(type);
  r.type_size = H5Tget_size(type);
  r.has_units = H5Aexists(ds, "units") > 0;
  H5Tclose(type);
  H5Pclose(dcpl);
  H5Sclose(space);
  H5Dclose(ds);
  H5Fclose(f);
  return r;
}

void write_row(HistoryWriter& w, int i) {
  w.begin_row();
  w.set_int("step", 100 * i);
  w.set("time", 1e-6 * i);
  const double pos[3] = {0.0, 0.0, 0.01 - 1e-5 * i};
  w.set("walls/top/position", pos);
  w.set("stress/axial", -1.5e5 * i);
  w.end_row();
}

HistoryWriter make_history(const std::string& path, int flush_every) {
  HistoryWriter w(path);
  w.set_flush_every(flush_every);
  w.add_int_column("step", "1");
  w.add_column("time", "s");
  w.add_column("walls/top/position", "m", 3);
  w.add_column("stress/axial", "Pa");
  return w;
}

TEST_F(OutputTest, HistoryRowsSurviveFlushesAndDestruction) {
  const std::string path = file("history.h5");
  {
    HistoryWriter w = make_history(path, 4);
    for (int i = 0; i < 9; ++i) write_row(w, i);
    EXPECT_EQ(w.rows(), 9);
    EXPECT_EQ(w.rows_written(), 8);  // two automatic flushes, one row buffered

    // Readable while the writer lives, with the flushed rows only.
    EXPECT_EQ(HistoryWriter::read_int_column(path, "step").size(), 8u);
    // What is on disk now is consistent on its own (an interrupted run keeps it): a byte
    // copy is a different file to HDF5, so this reads the disk, not the writer's caches.
    const std::string snapshot = file("snapshot.h5");
    fs::copy_file(path, snapshot);
    EXPECT_EQ(HistoryWriter::read_column(snapshot, "walls/top/position").size(), 8u * 3);
    EXPECT_EQ(HistoryWriter::read_column(snapshot, "time").size(), 8u);
    // Another process can open it: the writer holds no lock that would refuse a reader.
    const int fd = ::open(path.c_str(), O_RDONLY);
    ASSERT_GE(fd, 0);
    EXPECT_EQ(::flock(fd, LOCK_SH | LOCK_NB), 0) << std::strerror(errno);
    ::close(fd);

    write_row(w, 9);  // buffered; written by the destructor
  }

  const auto step = HistoryWriter::read_int_column(path, "step");
  const auto time = HistoryWriter::read_column(path, "time");
  const auto pos = HistoryWriter::read_column(path, "walls/top/position");
  const auto stress = HistoryWriter::read_column(path, "stress/axial");
  ASSERT_EQ(step.size(), 10u);
  ASSERT_EQ(time.size(), 10u);
  ASSERT_EQ(pos.size(), 30u);
  ASSERT_EQ(stress.size(), 10u);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(step[i], 100 * i);
    EXPECT_EQ(time[i], 1e-6 * i);
    EXPECT_EQ(pos[3 * i + 0], 0.0);
    EXPECT_EQ(pos[3 * i + 2], 0.01 - 1e-5 * i);
    EXPECT_EQ(stress[i], -1.5e5 * i);
  }
  EXPECT_EQ(HistoryWriter::read_units(path, "time"), "s");
  EXPECT_EQ(HistoryWriter::read_units(path, "walls/top/position"), "m");
  EXPECT_EQ(HistoryWriter::read_units(path, "stress/axial"), "Pa");
  EXPECT_EQ(HistoryWriter::read_units(path, "step"), "1");
  EXPECT_EQ(HistoryWriter::list_datasets(path),
            (std::vector<std::string>{"step", "stress/axial", "time", "walls/top/position"}));

  const RawDataset t = inspect_raw(path, "time");
  EXPECT_TRUE(t.chunked);
  EXPECT_EQ(t.dims, (std::vector<hsize_t>{10}));
  EXPECT_EQ(t.max_dims, (std::vector<hsize_t>{H5S_UNLIMITED}));
  EXPECT_EQ(t.type_class, H5T_FLOAT);
  EXPECT_EQ(t.type_size, 8u);
  EXPECT_TRUE(t.has_units);

  const RawDataset p = inspect_raw(path, "walls/top/position");
  EXPECT_TRUE(p.chunked);
  EXPECT_EQ(p.dims, (std::vector<hsize_t>{10, 3}));
  EXPECT_EQ(p.max_dims, (std::vector<hsize_t>{H5S_UNLIMITED, 3}));
  ASSERT_EQ(p.chunk.size(), 2u);
  EXPECT_EQ(p.chunk[1], 3u);
  EXPECT_TRUE(p.has_units);

  const RawDataset s = inspect_raw(path, "step");
  EXPECT_TRUE(s.chunked);
  EXPECT_EQ(s.max_dims, (std::vector<hsize_t>{H5S_UNLIMITED}));
  EXPECT_EQ(s.type_class, H5T_INTEGER);
  EXPECT_EQ(s.type_size, 8u);
  EXPECT_TRUE(s.has_units);
}

TEST_F(OutputTest, HistoryKeepsRawDoublesBitForBit) {
  const std::vector<double> values = {0.1 + 0.2,
                                      -0.0,
                                      std::numeric_limits<double>::denorm_min(),
                                      std::numeric_limits<double>::infinity(),
                                      std::bit_cast<double>(std::uint64_t{0x7ff8000000000123}),
                                      -1.0 / 3.0};
  for (const char* name : {"a.h5", "b.h5"}) {
    HistoryWriter w(file(name));
    w.set_flush_every(4);
    w.add_column("x", "1");
    for (const double v : values) {
      w.begin_row();
      w.set("x", v);
      w.end_row();
    }
  }
  const auto a = HistoryWriter::read_column(file("a.h5"), "x");
  const auto b = HistoryWriter::read_column(file("b.h5"), "x");
  EXPECT_EQ(bits(a), bits(values));
  EXPECT_EQ(bits(a), bits(b));
}

TEST_F(OutputTest, HistoryExplicitFlushAndFileAttributes) {
  const std::string path = file("history.h5");
  HistoryWriter w = make_history(path, 100);
  w.set_attribute("engine_version", "0.1.0-test");
  w.set_attribute("dt", 1.25e-7);
  w.set_attribute("dt", 2.5e-7);  // replaces
  w.set_attribute("dt_derivation", "0.8 * sqrt(m/k)");
  write_row(w, 0);
  write_row(w, 1);
  EXPECT_EQ(w.rows_written(), 0);
  EXPECT_TRUE(HistoryWriter::read_column(path, "time").empty());
  w.flush();
  EXPECT_EQ(w.rows_written(), 2);
  EXPECT_EQ(HistoryWriter::read_column(path, "time").size(), 2u);
  EXPECT_EQ(HistoryWriter::read_string_attribute(path, "engine_version"), "0.1.0-test");
  EXPECT_EQ(HistoryWriter::read_double_attribute(path, "dt"), 2.5e-7);
  EXPECT_EQ(HistoryWriter::read_string_attribute(path, "dt_derivation"), "0.8 * sqrt(m/k)");
  w.close();
  EXPECT_EQ(HistoryWriter::read_column(path, "stress/axial").size(), 2u);
}

TEST_F(OutputTest, HistoryWithoutRowsHasEmptyExtendibleDatasets) {
  const std::string path = file("history.h5");
  { HistoryWriter w = make_history(path, 4); }
  EXPECT_TRUE(HistoryWriter::read_column(path, "time").empty());
  const RawDataset p = inspect_raw(path, "walls/top/position");
  EXPECT_EQ(p.dims, (std::vector<hsize_t>{0, 3}));
  EXPECT_EQ(p.max_dims, (std::vector<hsize_t>{H5S_UNLIMITED, 3}));
}

// Runs f, expecting an exception whose message contains `needle`.
template <class F>
void expect_error_naming(F&& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one naming " << needle;
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST_F(OutputTest, HistoryMisuseIsReported) {
  const std::string path = file("history.h5");
  HistoryWriter w = make_history(path, 4);
  expect_error_naming([&] { w.add_column("time", "s"); }, "time");  // twice
  expect_error_naming([&] { w.add_column("walls//x", "m"); }, "walls//x");
  expect_error_naming([&] { w.add_column("/abs", "m"); }, "/abs");
  expect_error_naming([&] { w.add_column("w", "m", 0); }, "w");
  expect_error_naming([&] { w.add_column("time/x", "s"); }, "nest");     // under a dataset
  expect_error_naming([&] { w.add_column("walls/top", "m"); }, "nest");  // over one
  expect_error_naming([&] { w.set("time", 1.0); }, "time");              // outside a row

  w.begin_row();
  w.set_int("step", 0);
  w.set("time", 0.0);
  expect_error_naming([&] { w.set("time", 1.0); }, "time");  // set twice
  expect_error_naming([&] { w.set("nope", 1.0); }, "nope");  // undeclared
  expect_error_naming([&] { w.set("stress/axial", std::vector<double>{1, 2}); }, "stress/axial");
  expect_error_naming([&] { w.set("walls/top/position", 1.0); }, "walls/top/position");
  expect_error_naming([&] { w.set("step", 1.0); }, "step");  // int column
  expect_error_naming([&] { w.set_int("stress/axial", 1); }, "stress/axial");
  w.set("stress/axial", 1.0);
  expect_error_naming([&] { w.end_row(); }, "walls/top/position");  // not set: row dropped
  EXPECT_EQ(w.rows(), 0);

  write_row(w, 1);  // the writer goes on after a dropped row
  EXPECT_EQ(w.rows(), 1);
  expect_error_naming([&] { w.add_column("late", "1"); }, "late");
  w.close();
  EXPECT_EQ(HistoryWriter::read_int_column(path, "step"), (std::vector<std::int64_t>{100}));
  EXPECT_THROW(w.begin_row(), std::logic_error);  // closed

  expect_error_naming([&] { HistoryWriter::read_column(file("missing.h5"), "time"); },
                      "missing.h5");
  expect_error_naming([&] { HistoryWriter::read_column(path, "nope"); }, "nope");
  expect_error_naming([&] { HistoryWriter::read_column(path, "step"); }, "step");  // int
  expect_error_naming([&] { HistoryWriter w2(file("no/such/dir/h.h5")); }, "no/such/dir/h.h5");
}

TEST(Json, DumpsNestedValuesInInsertionOrder) {
  JsonValue v;
  v["name"] = "run";
  v["steps"] = 1000;
  v["ok"] = true;
  v["none"] = nullptr;
  v["walls"]["top"]["position"] = JsonValue::array({0.0, 0.5, -2.0});
  v["empty_array"] = JsonValue::array();
  v["empty_object"] = JsonValue::object();
  v["steps"] = 2000;  // replaces in place, keeps the position
  EXPECT_EQ(dem::json_text(v),
            "{\n"
            "  \"name\": \"run\",\n"
            "  \"steps\": 2000,\n"
            "  \"ok\": true,\n"
            "  \"none\": null,\n"
            "  \"walls\": {\n"
            "    \"top\": {\n"
            "      \"position\": [\n"
            "        0.0,\n"
            "        0.5,\n"
            "        -2.0\n"
            "      ]\n"
            "    }\n"
            "  },\n"
            "  \"empty_array\": [],\n"
            "  \"empty_object\": {}\n"
            "}");
  EXPECT_EQ(
      dem::json_text(JsonValue::object({{"a", JsonValue::array({1, "x"})}, {"b", false}}), -1),
      "{\"a\":[1,\"x\"],\"b\":false}");
}

TEST(Json, EscapesStrings) {
  const JsonValue s("q\" b\\ s/ \n\r\t\b\f \x01\x1f \xc3\xa9");
  EXPECT_EQ(dem::json_text(s), "\"q\\\" b\\\\ s/ \\n\\r\\t\\b\\f \\u0001\\u001f \xc3\xa9\"");
  JsonValue o;
  o["k\"ey"] = 1;
  EXPECT_EQ(dem::json_text(o, -1), "{\"k\\\"ey\":1}");
}

TEST(Json, NumbersRoundTrip) {
  for (const double d : {0.1, 1.0 / 3.0, 6.02214076e23, -1e-300, 5e-324, 1e21, 123456789.0}) {
    const std::string text = dem::json_text(JsonValue(d));
    EXPECT_EQ(std::bit_cast<std::uint64_t>(std::strtod(text.c_str(), nullptr)),
              std::bit_cast<std::uint64_t>(d))
        << text;
    EXPECT_NE(text.find_first_of(".e"), std::string::npos) << text;  // stays a double
  }
  EXPECT_EQ(dem::json_text(JsonValue(1.0)), "1.0");
  EXPECT_EQ(dem::json_text(JsonValue(std::nan(""))), "null");
  EXPECT_EQ(dem::json_text(JsonValue(-std::numeric_limits<double>::infinity())), "null");
  EXPECT_EQ(dem::json_text(JsonValue(std::numeric_limits<std::int64_t>::min())),
            "-9223372036854775808");
  EXPECT_EQ(dem::json_text(JsonValue(std::uint64_t{9223372036854775807u})), "9223372036854775807");
  EXPECT_EQ(dem::json_text(JsonValue(std::uint64_t{18446744073709551615u})),
            "18446744073709551615");
}

// A user's path or scene name need not be UTF-8: the summary is still written.
TEST(Json, BytesThatAreNotUtf8AreWrittenAsReplacementCharacters) {
  EXPECT_EQ(dem::json_text(JsonValue("run \xff\xfe")), "\"run \xef\xbf\xbd\xef\xbf\xbd\"");
}

TEST_F(OutputTest, JsonFileIsWrittenAtomically) {
  const std::string path = file("summary.json");
  std::ofstream(path) << "old";
  JsonValue v;
  v["final_porosity"] = 0.375;
  dem::write_json_file_atomically(path, v);
  EXPECT_EQ(slurp(path), dem::json_text(v) + "\n");
  EXPECT_FALSE(fs::exists(path + ".tmp"));

  const std::string bad = file("no/such/dir/summary.json");
  EXPECT_THROW(dem::write_json_file_atomically(bad, v), std::runtime_error);
  EXPECT_FALSE(fs::exists(bad + ".tmp"));
}

TEST_F(OutputTest, RunDirectoryIsCreatedAndChecked) {
  const std::string nested = file("a/b/c");
  dem::prepare_run_directory(nested);
  EXPECT_TRUE(fs::is_directory(nested));
  dem::prepare_run_directory(nested);  // existing: fine
  EXPECT_TRUE(fs::is_empty(nested));   // the write probe is removed

  const std::string plain = file("plain");
  std::ofstream(plain) << "x";
  expect_error_naming([&] { dem::prepare_run_directory(plain); }, "not a directory");
  expect_error_naming([&] { dem::prepare_run_directory(plain + "/sub"); }, plain);
  EXPECT_THROW(dem::prepare_run_directory(""), std::invalid_argument);
}

TEST_F(OutputTest, RunDirectoryMustBeWritable) {
  if (::geteuid() == 0) GTEST_SKIP() << "root writes through directory modes";
  const std::string locked = file("locked");
  fs::create_directory(locked);
  fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
  expect_error_naming([&] { dem::prepare_run_directory(locked); }, "not writable");
  fs::permissions(locked, fs::perms::owner_all);
}

}  // namespace
