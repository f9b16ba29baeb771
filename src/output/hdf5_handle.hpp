// RAII over the HDF5 C API: every id is owned by a move-only Handle that closes it with the
// H5*close matching its kind, and every failing call becomes a std::runtime_error naming the
// operation and the file (HDF5's own stack printing is silenced, its deepest message is kept).
// Host-only.
#pragma once

#include <hdf5.h>

#include <string>
#include <string_view>

namespace dem::h5 {

enum class Kind { file, group, dataset, dataspace, datatype, property_list, attribute };

class Handle {
 public:
  Handle() noexcept = default;
  Handle(hid_t id, Kind kind) noexcept : id_(id), kind_(kind) {}
  Handle(Handle&& other) noexcept;
  Handle& operator=(Handle&& other) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle();

  hid_t get() const noexcept { return id_; }
  Kind kind() const noexcept { return kind_; }
  explicit operator bool() const noexcept { return id_ >= 0; }
  // Closes now and reports a failure (the destructor cannot); a closed handle is empty.
  void close(std::string_view file = {});

 private:
  hid_t id_ = H5I_INVALID_HID;
  Kind kind_ = Kind::file;
};

// Throws "HDF5: <op> failed (file '<file>'): <HDF5's message>".
[[noreturn]] void fail(std::string_view op, std::string_view file);
// Wraps an id returned by an H5*create/open call, throwing if it is negative.
Handle check_id(hid_t id, Kind kind, std::string_view op, std::string_view file);
// For herr_t results.
void check(herr_t status, std::string_view op, std::string_view file);
// For htri_t results (H5Lexists, H5Aexists...): true/false, throws if negative.
bool check_tri(htri_t result, std::string_view op, std::string_view file);

// Turns off HDF5's automatic printing of error stacks: failures surface as exceptions instead.
void silence_error_printing() noexcept;

// File access list shared by writers and readers. File locking is off so that a history can
// be read by another process (h5py, h5dump) while the run is writing it; HDF5 1.10 refuses
// to open one file twice in a process with different locking settings, hence one list.
Handle file_access_plist(std::string_view file);
Handle create_file(const std::string& path);  // truncates
Handle create_dataset(hid_t file, const std::string& name, hid_t type, hid_t space,
                      const std::string& path);

// Attributes of a file, group or dataset; setting a name again replaces it. Strings are
// variable-length UTF-8 (h5py reads them as str).
void write_string_attribute(hid_t obj, const std::string& name, const std::string& value,
                            const std::string& file);
void write_double_attribute(hid_t obj, const std::string& name, double value,
                            const std::string& file);
void write_int_attribute(hid_t obj, const std::string& name, std::int64_t value,
                         const std::string& file);
Handle open_file_read(const std::string& path);   // read-only
Handle open_file_write(const std::string& path);  // read-write, must exist

}  // namespace dem::h5
