#include "output/table_file.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "output/hdf5_handle.hpp"

namespace dem {

using h5::check;
using h5::check_id;
using h5::Handle;
using h5::Kind;

struct TableFile::Impl {
  std::string path, tmp;
  Handle file;
};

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
}

void TableFile::write_int(const std::string& name, const std::string& units,
                          std::span<const std::int64_t> values, int width) {
  if (width < 1 || values.size() % static_cast<std::size_t>(width) != 0)
    throw std::invalid_argument("table '" + name + "': size is not a multiple of the width");
  write_dataset(impl_->file.get(), name, units, H5T_STD_I64LE, H5T_NATIVE_INT64, values.data(),
                values.size() / width, width, impl_->tmp);
}

void TableFile::set_attribute(const std::string& name, const std::string& value) {
  h5::write_string_attribute(impl_->file.get(), name, value, impl_->tmp);
}

void TableFile::close() {
  check(H5Fflush(impl_->file.get(), H5F_SCOPE_GLOBAL), "H5Fflush", impl_->tmp);
  impl_->file.close(impl_->tmp);
  std::filesystem::rename(impl_->tmp, impl_->path);
}

}  // namespace dem
