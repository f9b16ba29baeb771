// Helpers of the robustness tests (issue 34): a good specimen written by `dem prepare` of the
// compress smoke scene, copied per test and damaged with the HDF5 C API, and an expectation
// that a call throws std::invalid_argument naming given parts.
#pragma once

#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "e2e/e2e_common.hpp"

namespace dem::robustness {

namespace fs = std::filesystem;
using e2e::DemResult;
using e2e::EnvVar;

// The `dem` under test; the DEM_BINARY environment variable, when set, names another build
// (the code before a fix, to see these tests fail there).
inline std::string dem_under_test() {
  const char* p = std::getenv("DEM_BINARY");
  return p && *p ? std::string(p) : dem::test::dem_binary();
}

// As e2e::run_dem (OpenMP threads that sleep at barriers), on dem_under_test().
inline DemResult run_dem(const std::vector<std::string>& args, std::vector<EnvVar> env = {}) {
  env.insert(env.begin(), EnvVar{"OMP_WAIT_POLICY", "passive"});
  return dem::test::run_program(dem_under_test(), args, env);
}

// The specimen of `dem prepare` of the compress smoke scene (about 150 balls, no bonds, three
// walls), written once per test process (CTest runs tests in processes of their own, side by
// side: each writes its own).
inline const fs::path& good_specimen() {
  static const fs::path path = [] {
    const fs::path dir =
        dem::test::fresh_dir("robustness", "good-specimen-" + std::to_string(::getpid()));
    const DemResult r =
        run_dem({"prepare", e2e::compress_smoke(), "--out", dir.string(), "--threads", "1", "--set",
                 "pack.grow_steps=200", "--set", "pack.settle_steps=200"});
    EXPECT_EQ(r.status, 0) << r.describe();
    return dir / "specimen.h5";
  }();
  return path;
}

// A copy of the good specimen in the test's own directory.
inline fs::path specimen_copy() {
  const fs::path dir = e2e::test_dir();
  const fs::path copy = dir / "specimen.h5";
  fs::copy_file(good_specimen(), copy);
  return copy;
}

// Replaces dataset `name` of `path` by `values` of shape (n) or (n, width), as doubles
// (H5T_IEEE_F64LE) or int64 (H5T_STD_I64LE), the types write_specimen uses.
template <class T>
void replace_dataset(const fs::path& path, const std::string& name, const std::vector<T>& values,
                     int width = 1) {
  const bool real = std::is_floating_point_v<T>;
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0) << path;
  if (H5Lexists(file, name.c_str(), H5P_DEFAULT) > 0) H5Ldelete(file, name.c_str(), H5P_DEFAULT);
  const hsize_t dims[2] = {values.size() / static_cast<std::size_t>(width),
                           static_cast<hsize_t>(width)};
  const hid_t space = H5Screate_simple(width > 1 ? 2 : 1, dims, nullptr);
  const hid_t type = real ? H5T_IEEE_F64LE : H5T_STD_I64LE;
  const hid_t ds =
      H5Dcreate2(file, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(ds, 0) << name;
  if (!values.empty()) {
    ASSERT_GE(H5Dwrite(ds, real ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64, H5S_ALL, H5S_ALL,
                       H5P_DEFAULT, values.data()),
              0);
  }
  H5Dclose(ds);
  H5Sclose(space);
  H5Fclose(file);
}

inline void delete_attribute(const fs::path& path, const std::string& name) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0) << path;
  ASSERT_GE(H5Adelete(file, name.c_str()), 0) << name;
  H5Fclose(file);
}

// `f()` throws std::invalid_argument (bad input: exit status 2) whose message holds every
// part of `parts`.
inline void expect_refused(const std::function<void()>& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one naming " << parts.front();
  } catch (const std::invalid_argument& e) {
    for (const std::string& p : parts)
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos)
          << "'" << e.what() << "' does not name '" << p << "'";
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not std::invalid_argument (exit 2): " << e.what();
  }
}

}  // namespace dem::robustness
