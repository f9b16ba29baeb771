// Snapshots for ParaView (run.snapshot_every): snapshots.xdmf is well-formed XML and every
// HDF5 dataset it references exists with the stated shape and number type.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <regex>
#include <sstream>
#include <vector>

#include "e2e/e2e_common.hpp"

namespace dem::e2e {
namespace {

// Every tag closes in order (<a> ... </a>, or <a/>); the <?xml ...?> prolog is skipped.
bool well_formed(const std::string& xml) {
  std::vector<std::string> open;
  const std::regex tag(R"(<(/?)([A-Za-z_][\w.-]*)([^<>]*?)(/?)>)");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), tag); it != std::sregex_iterator();
       ++it) {
    const auto& m = *it;
    if (m[1].length() > 0) {
      if (open.empty() || open.back() != m[2].str()) return false;
      open.pop_back();
    } else if (m[4].length() == 0) {
      open.push_back(m[2].str());
    }
  }
  return open.empty() && xml.find("<Xdmf") != std::string::npos;
}

std::vector<hsize_t> dataset_shape(const fs::path& file, const std::string& path, bool& is_int) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return {};
  std::vector<hsize_t> dims;
  const hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  if (d >= 0) {
    const hid_t s = H5Dget_space(d);
    dims.resize(H5Sget_simple_extent_ndims(s));
    H5Sget_simple_extent_dims(s, dims.data(), nullptr);
    const hid_t t = H5Dget_type(d);
    is_int = H5Tget_class(t) == H5T_INTEGER;
    H5Tclose(t);
    H5Sclose(s);
    H5Dclose(d);
  }
  H5Fclose(f);
  return dims;
}

TEST(Snapshots, XdmfIsValidAndItsDatasetsExistWithTheStatedShapes) {
  const fs::path out = test_dir() / "run";
  const DemResult r = run_dem({"run", burgers_smoke(), "--out", out.string(), "--set",
                               "run.snapshot_every=400", "--threads", "1"});
  ASSERT_EQ(r.status, 0) << r.describe();
  const std::string xml = read_text_file(out / "snapshots.xdmf");
  EXPECT_TRUE(well_formed(xml)) << xml.substr(0, 2000);
  // Start, every 400 steps of the 1000-step run, end: 4 time steps.
  const std::regex time(R"(<Time Value="([^"]+)\"/>)");
  EXPECT_EQ(
      std::distance(std::sregex_iterator(xml.begin(), xml.end(), time), std::sregex_iterator()), 4);
  const std::regex item(
      R"re(<DataItem Dimensions="([^"]+)" NumberType="(\w+)" Precision="8" Format="HDF">([^:<]+):/([^<]+)</DataItem>)re");
  int items = 0, contact_grids = 0;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), item); it != std::sregex_iterator();
       ++it, ++items) {
    const auto& m = *it;
    std::vector<hsize_t> stated;
    std::istringstream dims(m[1].str());
    for (hsize_t v; dims >> v;) stated.push_back(v);
    bool is_int = false;
    const auto shape = dataset_shape(out / m[3].str(), m[4].str(), is_int);
    EXPECT_EQ(shape, stated) << m[3] << ":/" << m[4];
    EXPECT_EQ(is_int, m[2].str() == "Int") << m[4];
    if (m[4].str() == "contacts/connectivity") ++contact_grids;
  }
  EXPECT_GE(items, 4 * 5);
  EXPECT_GE(contact_grids, 3);  // the bonded pack has contacts
}

}  // namespace
}  // namespace dem::e2e
