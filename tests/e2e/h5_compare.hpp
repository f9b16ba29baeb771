// Bit-for-bit comparison of the datasets of two HDF5 outputs (history.h5, breaks.h5,
// checkpoint.h5) for the determinism and restart tests.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "output/history_writer.hpp"

namespace dem::e2e {

// The raw bytes of a dataset (doubles or int64), read without conversion.
inline std::vector<unsigned char> raw_dataset(const std::string& h5, const std::string& name) {
  std::vector<unsigned char> bytes;
  try {
    const std::vector<double> v = HistoryWriter::read_column(h5, name);
    bytes.resize(v.size() * sizeof(double));
    if (!v.empty()) std::memcpy(bytes.data(), v.data(), bytes.size());
  } catch (const std::runtime_error&) {  // an integer dataset
    const std::vector<std::int64_t> v = HistoryWriter::read_int_column(h5, name);
    bytes.resize(v.size() * sizeof(std::int64_t));
    if (!v.empty()) std::memcpy(bytes.data(), v.data(), bytes.size());
  }
  return bytes;
}

// Index of the first differing element of two equally long arrays of 8-byte values.
inline std::size_t first_difference(const std::vector<unsigned char>& a,
                                    const std::vector<unsigned char>& b) {
  for (std::size_t i = 0; i + 8 <= a.size(); i += 8)
    if (std::memcmp(a.data() + i, b.data() + i, 8) != 0) return i / 8;
  return a.size() / 8;
}

// Both files hold the same datasets (but those named in `skip`) with the same bytes;
// `what` names the pair in failure messages.
inline void expect_same_datasets(const std::filesystem::path& a, const std::filesystem::path& b,
                                 const std::string& what,
                                 const std::vector<std::string>& skip = {}) {
  auto kept = [&](std::vector<std::string> names) {
    std::erase_if(names, [&](const std::string& n) {
      return std::find(skip.begin(), skip.end(), n) != skip.end();
    });
    return names;
  };
  const std::vector<std::string> names = kept(HistoryWriter::list_datasets(a.string()));
  ASSERT_FALSE(names.empty()) << a;
  ASSERT_EQ(kept(HistoryWriter::list_datasets(b.string())), names) << what;
  for (const std::string& name : names) {
    const std::vector<unsigned char> x = raw_dataset(a.string(), name);
    const std::vector<unsigned char> y = raw_dataset(b.string(), name);
    ASSERT_EQ(x.size(), y.size()) << name << ": " << what;
    EXPECT_TRUE(x.empty() || std::memcmp(x.data(), y.data(), x.size()) == 0)
        << name << " differs: " << what << " (first at element " << first_difference(x, y) << ")";
  }
}

}  // namespace dem::e2e
