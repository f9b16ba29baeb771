#include "output/table_file.hpp"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "output/hdf5_handle.hpp"
#include "output/history_writer.hpp"

namespace dem {

using h5::check;
using h5::check_id;
using h5::Handle;
using h5::Kind;

struct TableFile::Impl {
  std::string path, tmp;
  Handle file;
  std::uint64_t hash = 0;  // XOR of the items' hashes: independent of their order
  std::string hashed_attributes;
  std::string hashed_numbers;  // names of the numeric attributes
};

namespace {

// FNV-1a over a name and bytes.
std::uint64_t item_hash(const std::string& name, const void* data, std::size_t bytes) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](const unsigned char* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  };
  mix(reinterpret_cast<const unsigned char*>(name.data()), name.size() + 1);
  mix(static_cast<const unsigned char*>(data), bytes);
  return h;
}

std::string hex(std::uint64_t h) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

}  // namespace

TableFile::TableFile(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->tmp = path + ".tmp";
  impl_->file = h5::create_file(impl_->tmp);
}

TableFile::~TableFile() {
  if (!impl_ || !impl_->file) return;
  impl_->file = Handle();
  std::error_code ignored;
  std::filesystem::remove(impl_->tmp, ignored);
}

namespace {

void write_dataset(hid_t file, const std::string& name, const std::string& units, hid_t file_type,
                   hid_t mem_type, const void* data, hsize_t rows, int width,
                   const std::string& path) {
  const hsize_t dims[2] = {rows, static_cast<hsize_t>(width)};
  const Handle space = check_id(H5Screate_simple(width > 1 ? 2 : 1, dims, nullptr), Kind::dataspace,
                                "H5Screate_simple", path);
  const Handle ds = h5::create_dataset(file, name, file_type, space.get(), path);
  if (rows > 0)
    check(H5Dwrite(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
          "write dataset " + name, path);
  h5::write_string_attribute(ds.get(), "units", units, path);
}

}  // namespace

void TableFile::write(const std::string& name, const std::string& units,
                      std::span<const double> values, int width) {
  if (width < 1 || values.size() % static_cast<std::size_t>(width) != 0)
    throw std::invalid_argument("table '" + name + "': size is not a multiple of the width");
  write_dataset(impl_->file.get(), name, units, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, values.data(),
                values.size() / width, width, impl_->tmp);
  impl_->hash ^= item_hash(name, values.data(), values.size_bytes());
}

void TableFile::write_int(const std::string& name, const std::string& units,
                          std::span<const std::int64_t> values, int width) {
  if (width < 1 || values.size() % static_cast<std::size_t>(width) != 0)
    throw std::invalid_argument("table '" + name + "': size is not a multiple of the width");
  write_dataset(impl_->file.get(), name, units, H5T_STD_I64LE, H5T_NATIVE_INT64, values.data(),
                values.size() / width, width, impl_->tmp);
  impl_->hash ^= item_hash(name, values.data(), values.size_bytes());
}

void TableFile::set_attribute(const std::string& name, const std::string& value) {
  h5::write_string_attribute(impl_->file.get(), name, value, impl_->tmp);
  impl_->hash ^= item_hash("@" + name, value.data(), value.size());
  impl_->hashed_attributes += name + "\n";
}

void TableFile::set_attribute(const std::string& name, double value) {
  h5::write_double_attribute(impl_->file.get(), name, value, impl_->tmp);
  impl_->hash ^= item_hash("@" + name, &value, sizeof value);
  impl_->hashed_numbers += name + "\n";
}

void TableFile::set_attribute(const std::string& name, std::int64_t value) {
  h5::write_int_attribute(impl_->file.get(), name, value, impl_->tmp);
  impl_->hash ^= item_hash("@" + name, &value, sizeof value);
  impl_->hashed_numbers += name + "\n";
}

void TableFile::close() {
  h5::write_string_attribute(impl_->file.get(), "hashed_attributes", impl_->hashed_attributes,
                             impl_->tmp);
  if (!impl_->hashed_numbers.empty())
    h5::write_string_attribute(impl_->file.get(), "hashed_number_attributes", impl_->hashed_numbers,
                               impl_->tmp);
  h5::write_string_attribute(impl_->file.get(), "content_hash", hex(impl_->hash), impl_->tmp);
  check(H5Fflush(impl_->file.get(), H5F_SCOPE_GLOBAL), "H5Fflush", impl_->tmp);
  impl_->file.close(impl_->tmp);
  std::filesystem::rename(impl_->tmp, impl_->path);
}

void TableFile::verify(const std::string& path) {
  using H = HistoryWriter;
  std::uint64_t hash = 0;
  for (const std::string& name : H::list_datasets(path)) {
    try {
      const std::vector<double> v = H::read_column(path, name);
      hash ^= item_hash(name, v.data(), v.size() * sizeof(double));
    } catch (const std::runtime_error&) {  // an integer dataset
      const std::vector<std::int64_t> v = H::read_int_column(path, name);
      hash ^= item_hash(name, v.data(), v.size() * sizeof(std::int64_t));
    }
  }
  std::istringstream names(H::read_string_attribute(path, "hashed_attributes"));
  for (std::string name; std::getline(names, name);) {
    const std::string value = H::read_string_attribute(path, name);
    hash ^= item_hash("@" + name, value.data(), value.size());
  }
  if (H::has_attribute(path, "hashed_number_attributes")) {
    std::istringstream numbers(H::read_string_attribute(path, "hashed_number_attributes"));
    for (std::string name; std::getline(numbers, name);) {
      try {
        const double v = H::read_double_attribute(path, name);
        hash ^= item_hash("@" + name, &v, sizeof v);
      } catch (const std::runtime_error&) {  // an integer attribute
        const std::int64_t v = H::read_int_attribute(path, name);
        hash ^= item_hash("@" + name, &v, sizeof v);
      }
    }
  }
  const std::string stored = H::read_string_attribute(path, "content_hash");
  if (stored != hex(hash))
    throw std::runtime_error("'" + path + "': content hash " + hex(hash) + " differs from the " +
                             stored + " it was written with (the file was changed or damaged)");
}

}  // namespace dem
