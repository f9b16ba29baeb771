#include "output/hdf5_handle.hpp"

#include <stdexcept>
#include <utility>

namespace dem::h5 {

namespace {

herr_t close_id(hid_t id, Kind kind) noexcept {
  switch (kind) {
    case Kind::file:
      return H5Fclose(id);
    case Kind::group:
      return H5Gclose(id);
    case Kind::dataset:
      return H5Dclose(id);
    case Kind::dataspace:
      return H5Sclose(id);
    case Kind::datatype:
      return H5Tclose(id);
    case Kind::property_list:
      return H5Pclose(id);
    case Kind::attribute:
      return H5Aclose(id);
  }
  return -1;
}

// The first error pushed is the most specific one (it carries errno and the file name).
herr_t keep_innermost(unsigned n, const H5E_error2_t* err, void* out) {
  if (n == 0 && err->desc != nullptr) *static_cast<std::string*>(out) = err->desc;
  return 0;
}

}  // namespace

Handle::Handle(Handle&& other) noexcept
    : id_(std::exchange(other.id_, H5I_INVALID_HID)), kind_(other.kind_) {}

Handle& Handle::operator=(Handle&& other) noexcept {
  if (this != &other) {
    if (id_ >= 0) close_id(id_, kind_);
    id_ = std::exchange(other.id_, H5I_INVALID_HID);
    kind_ = other.kind_;
  }
  return *this;
}

Handle::~Handle() {
  if (id_ >= 0) close_id(id_, kind_);
}

void Handle::close(std::string_view file) {
  if (id_ < 0) return;
  const herr_t status = close_id(std::exchange(id_, H5I_INVALID_HID), kind_);
  check(status, "close", file);
}

void fail(std::string_view op, std::string_view file) {
  std::string detail;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, keep_innermost, &detail);
  std::string msg = "HDF5: " + std::string(op) + " failed (file '" + std::string(file) + "')";
  if (!detail.empty()) msg += ": " + detail;
  throw std::runtime_error(msg);
}

Handle check_id(hid_t id, Kind kind, std::string_view op, std::string_view file) {
  if (id < 0) fail(op, file);
  return Handle(id, kind);
}

void check(herr_t status, std::string_view op, std::string_view file) {
  if (status < 0) fail(op, file);
}

bool check_tri(htri_t result, std::string_view op, std::string_view file) {
  if (result < 0) fail(op, file);
  return result > 0;
}

void silence_error_printing() noexcept { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

Handle file_access_plist(std::string_view file) {
  Handle fapl =
      check_id(H5Pcreate(H5P_FILE_ACCESS), Kind::property_list, "H5Pcreate(file access)", file);
#if H5_VERSION_GE(1, 10, 7)
  check(H5Pset_file_locking(fapl.get(), false, true), "H5Pset_file_locking", file);
#endif
  return fapl;
}

// Files are written in the HDF5 1.8 format (not the library's oldest default), whose object
// headers and superblock carry checksums: a damaged header is refused by the library instead
// of being parsed (a flipped byte of an attribute message in the default format crashed
// H5Aread; issue 34 fuzz pass). Not the 1.10 format: its superblock marks a file open for
// writing and readers are refused while a run writes (dem plot of a running run).
Handle create_file(const std::string& path) {
  silence_error_printing();
  const Handle fapl = file_access_plist(path);
#if H5_VERSION_GE(1, 10, 2)
  check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18), "H5Pset_libver_bounds",
        path);
#else
  check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_LATEST, H5F_LIBVER_LATEST),
        "H5Pset_libver_bounds", path);
#endif
  return check_id(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), Kind::file,
                  "create file", path);
}

Handle open_file_read(const std::string& path) {
  silence_error_printing();
  const Handle fapl = file_access_plist(path);
  return check_id(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get()), Kind::file, "open file", path);
}

Handle open_file_write(const std::string& path) {
  silence_error_printing();
  const Handle fapl = file_access_plist(path);
  return check_id(H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl.get()), Kind::file, "open file", path);
}

static void delete_attribute_if_present(hid_t obj, const std::string& name,
                                        const std::string& file) {
  if (check_tri(H5Aexists(obj, name.c_str()), "H5Aexists " + name, file))
    check(H5Adelete(obj, name.c_str()), "H5Adelete " + name, file);
}

// Fixed-length UTF-8, NULLPAD: stored in the object header, which the 1.8 format
// checksums (create_file). A variable-length string lives in the global heap, which has no
// checksum: one flipped byte there sent H5Aread into an endless loop (issue 34 fuzz pass).
// h5py reads these as bytes (.decode() gives str).
void write_string_attribute(hid_t obj, const std::string& name, const std::string& value,
                            const std::string& file) {
  delete_attribute_if_present(obj, name, file);
  const std::string stored = value.empty() ? std::string(1, '\0') : value;
  const Handle type = check_id(H5Tcopy(H5T_C_S1), Kind::datatype, "H5Tcopy", file);
  check(H5Tset_size(type.get(), stored.size()), "H5Tset_size", file);
  check(H5Tset_strpad(type.get(), H5T_STR_NULLPAD), "H5Tset_strpad", file);
  check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "H5Tset_cset", file);
  const Handle space = check_id(H5Screate(H5S_SCALAR), Kind::dataspace, "H5Screate", file);
  const Handle attr =
      check_id(H5Acreate2(obj, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
               Kind::attribute, "create attribute " + name, file);
  check(H5Awrite(attr.get(), type.get(), stored.data()), "write attribute " + name, file);
}

namespace {

// A scalar attribute `name` of file type `stored` from `value` of memory type `native`,
// replacing one of that name.
void write_scalar_attribute(hid_t obj, const std::string& name, hid_t stored, hid_t native,
                            const void* value, const std::string& file) {
  delete_attribute_if_present(obj, name, file);
  const Handle space = check_id(H5Screate(H5S_SCALAR), Kind::dataspace, "H5Screate", file);
  const Handle attr =
      check_id(H5Acreate2(obj, name.c_str(), stored, space.get(), H5P_DEFAULT, H5P_DEFAULT),
               Kind::attribute, "create attribute " + name, file);
  check(H5Awrite(attr.get(), native, value), "write attribute " + name, file);
}

}  // namespace

void write_double_attribute(hid_t obj, const std::string& name, double value,
                            const std::string& file) {
  write_scalar_attribute(obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value, file);
}

void write_int_attribute(hid_t obj, const std::string& name, std::int64_t value,
                         const std::string& file) {
  write_scalar_attribute(obj, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &value, file);
}

// Parent groups of "a/b/c" are created as needed (link creation property).
Handle create_dataset(hid_t file, const std::string& name, hid_t type, hid_t space,
                      const std::string& path) {
  const Handle lcpl = check_id(H5Pcreate(H5P_LINK_CREATE), Kind::property_list, "H5Pcreate", path);
  check(H5Pset_create_intermediate_group(lcpl.get(), 1), "H5Pset_create_intermediate_group", path);
  return check_id(H5Dcreate2(file, name.c_str(), type, space, lcpl.get(), H5P_DEFAULT, H5P_DEFAULT),
                  Kind::dataset, "create dataset " + name, path);
}

}  // namespace dem::h5
