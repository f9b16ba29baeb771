#include "output/history_writer.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include "output/hdf5_handle.hpp"

namespace dem {

namespace {

using h5::check;
using h5::check_id;
using h5::check_tri;
using h5::Handle;
using h5::Kind;
using h5::write_double_attribute;
using h5::write_string_attribute;

// Rows per chunk: large enough that a long run does not drown in chunk index entries, small
// enough (2 KiB per scalar column) that a short history stays small.
constexpr hsize_t kChunkRows = 256;

void validate_name(const std::string& name) {
  const bool empty_part = name.empty() || name.front() == '/' || name.back() == '/' ||
                          name.find("//") != std::string::npos;
  if (empty_part) throw std::invalid_argument("history column name '" + name + "' is malformed");
}

Handle open_attribute(hid_t file_id, const std::string& object, const std::string& name,
                      const std::string& file) {
  return check_id(H5Aopen_by_name(file_id, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
                  Kind::attribute, "open attribute " + object + ":" + name, file);
}

// Reads fixed-length strings too, so files written by other tools can be compared.
std::string read_string_attribute_at(hid_t file_id, const std::string& object,
                                     const std::string& name, const std::string& file) {
  const std::string what = "read attribute " + object + ":" + name;
  const Handle attr = open_attribute(file_id, object, name, file);
  const Handle ftype = check_id(H5Aget_type(attr.get()), Kind::datatype, "H5Aget_type", file);
  if (H5Tget_class(ftype.get()) != H5T_STRING) throw std::runtime_error(what + ": not a string");
  const Handle mtype = check_id(H5Tcopy(H5T_C_S1), Kind::datatype, "H5Tcopy", file);
  if (check_tri(H5Tis_variable_str(ftype.get()), "H5Tis_variable_str", file)) {
    check(H5Tset_size(mtype.get(), H5T_VARIABLE), "H5Tset_size", file);
    check(H5Tset_cset(mtype.get(), H5Tget_cset(ftype.get())), "H5Tset_cset", file);
    char* text = nullptr;
    check(H5Aread(attr.get(), mtype.get(), &text), what, file);
    std::string value = text != nullptr ? text : "";
    H5free_memory(text);
    return value;
  }
  // One more byte than stored so a NULLPAD string filling its width keeps its last char.
  const std::size_t size = H5Tget_size(ftype.get()) + 1;
  check(H5Tset_size(mtype.get(), size), "H5Tset_size", file);
  check(H5Tset_cset(mtype.get(), H5Tget_cset(ftype.get())), "H5Tset_cset", file);
  std::string value(size, '\0');
  check(H5Aread(attr.get(), mtype.get(), value.data()), what, file);
  value.resize(std::strlen(value.c_str()));
  return value;
}

template <class T>
std::vector<T> read_dataset(const std::string& path, const std::string& name, hid_t mem_type,
                            H5T_class_t expected) {
  const Handle file = h5::open_file_read(path);
  const Handle ds = check_id(H5Dopen2(file.get(), name.c_str(), H5P_DEFAULT), Kind::dataset,
                             "open dataset " + name, path);
  const Handle ftype = check_id(H5Dget_type(ds.get()), Kind::datatype, "H5Dget_type", path);
  // No silent int <-> float conversion: bit-identical comparisons rely on the raw values.
  if (H5Tget_class(ftype.get()) != expected)
    throw std::runtime_error("history '" + path + "': dataset " + name + " has another type");
  const Handle space = check_id(H5Dget_space(ds.get()), Kind::dataspace, "H5Dget_space", path);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n < 0) h5::fail("H5Sget_simple_extent_npoints " + name, path);
  std::vector<T> values(static_cast<std::size_t>(n));
  if (n > 0)
    check(H5Dread(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
          "read dataset " + name, path);
  return values;
}

herr_t collect_dataset(hid_t group, const char* name, const H5L_info_t* info, void* out) {
  if (info->type != H5L_TYPE_HARD) return 0;
  const hid_t obj = H5Oopen(group, name, H5P_DEFAULT);
  if (obj < 0) return -1;
  const bool is_dataset = H5Iget_type(obj) == H5I_DATASET;
  H5Oclose(obj);
  try {
    if (is_dataset) static_cast<std::vector<std::string>*>(out)->emplace_back(name);
  } catch (...) {
    return -1;  // exceptions must not cross HDF5's C frames
  }
  return 0;
}

struct HistoryColumn {
  std::string name;
  int width = 1;
  bool is_int = false;
  Handle dataset;
  std::vector<double> pending;  // buffered rows, row-major
  std::vector<std::int64_t> pending_int;
  std::vector<double> row;  // the row being built
  std::int64_t row_int = 0;
  bool row_set = false;
};

}  // namespace

struct HistoryWriter::Impl {
  std::string path;
  Handle file;  // declared before the columns so it is closed after them
  std::vector<HistoryColumn> columns;
  std::unordered_map<std::string, std::size_t> index;
  std::int64_t rows_written = 0;
  std::int64_t rows_pending = 0;
  bool in_row = false;
  int flush_every = 16;
  bool append = false;  // columns open the datasets of an existing file

  [[noreturn]] void misuse(const std::string& what) const {
    throw std::logic_error("history '" + path + "': " + what);
  }

  void add(const std::string& name, const std::string& units, int width, bool is_int);
  Handle open_appended(const std::string& name, int rank, hsize_t width, bool is_int);
  HistoryColumn& settable(const std::string& name, bool is_int, std::size_t width);
  void drop_row();
  void flush();
};

void HistoryWriter::Impl::add(const std::string& name, const std::string& units, int width,
                              bool is_int) {
  validate_name(name);
  if (width < 1) throw std::invalid_argument("history column " + name + ": width must be >= 1");
  if (in_row || rows_pending > 0 || (!append && rows_written > 0))
    misuse("column " + name + " declared after the first row");
  if (index.count(name) != 0) misuse("column " + name + " declared twice");
  // A dataset cannot also be a group; HDF5's own message for this is cryptic.
  const auto nests = [](const std::string& inner, const std::string& outer) {
    return inner.size() > outer.size() && inner[outer.size()] == '/' &&
           inner.compare(0, outer.size(), outer) == 0;
  };
  for (const HistoryColumn& col : columns)
    if (nests(name, col.name) || nests(col.name, name))
      misuse("columns " + name + " and " + col.name + " nest: a dataset cannot be a group");

  const int rank = width > 1 ? 2 : 1;
  const hsize_t w = static_cast<hsize_t>(width);
  const hsize_t dims[2] = {0, w};
  const hsize_t max_dims[2] = {H5S_UNLIMITED, w};
  const hsize_t chunk[2] = {kChunkRows, w};
  const Handle space = check_id(H5Screate_simple(rank, dims, max_dims), Kind::dataspace,
                                "H5Screate_simple " + name, path);
  const Handle dcpl = check_id(H5Pcreate(H5P_DATASET_CREATE), Kind::property_list,
                               "H5Pcreate(dataset create)", path);
  check(H5Pset_chunk(dcpl.get(), rank, chunk), "H5Pset_chunk " + name, path);
  const Handle lcpl =
      check_id(H5Pcreate(H5P_LINK_CREATE), Kind::property_list, "H5Pcreate(link create)", path);
  check(H5Pset_create_intermediate_group(lcpl.get(), 1), "H5Pset_create_intermediate_group", path);

  HistoryColumn col;
  col.name = name;
  col.width = width;
  col.is_int = is_int;
  col.row.resize(is_int ? 0 : w);
  if (append) {
    col.dataset = open_appended(name, rank, w, is_int);
    index.emplace(name, columns.size());
    columns.push_back(std::move(col));
    return;
  }
  col.dataset =
      check_id(H5Dcreate2(file.get(), name.c_str(), is_int ? H5T_STD_I64LE : H5T_IEEE_F64LE,
                          space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT),
               Kind::dataset, "create dataset " + name, path);
  write_string_attribute(col.dataset.get(), "units", units, path);
  index.emplace(name, columns.size());
  columns.push_back(std::move(col));
}

// An existing column of a resumed history, cut to the rows kept.
Handle HistoryWriter::Impl::open_appended(const std::string& name, int rank, hsize_t width,
                                          bool is_int) {
  if (!check_tri(H5Lexists(file.get(), name.c_str(), H5P_DEFAULT), "H5Lexists " + name, path))
    throw std::runtime_error("history '" + path + "' has no column " + name +
                             " to append to (written by another scene?)");
  Handle ds = check_id(H5Dopen2(file.get(), name.c_str(), H5P_DEFAULT), Kind::dataset,
                       "open dataset " + name, path);
  const Handle space = check_id(H5Dget_space(ds.get()), Kind::dataspace, "H5Dget_space", path);
  hsize_t dims[2] = {0, 1};
  const int have_rank = H5Sget_simple_extent_ndims(space.get());
  check(have_rank, "H5Sget_simple_extent_ndims " + name, path);
  if (have_rank != rank) throw std::runtime_error("history column " + name + ": rank differs");
  H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  if (rank == 2 && dims[1] != width)
    throw std::runtime_error("history column " + name + ": width differs");
  if (static_cast<std::int64_t>(dims[0]) < rows_written)
    throw std::runtime_error("history '" + path + "' column " + name + " has " +
                             std::to_string(dims[0]) + " rows, the checkpoint needs " +
                             std::to_string(rows_written));
  const Handle type = check_id(H5Dget_type(ds.get()), Kind::datatype, "H5Dget_type", path);
  if ((H5Tget_class(type.get()) == H5T_INTEGER) != is_int)
    throw std::runtime_error("history column " + name + ": type differs");
  const hsize_t extent[2] = {static_cast<hsize_t>(rows_written), width};
  check(H5Dset_extent(ds.get(), extent), "truncate dataset " + name, path);
  return ds;
}

HistoryColumn& HistoryWriter::Impl::settable(const std::string& name, bool is_int,
                                             std::size_t width) {
  if (!in_row) misuse("set " + name + " outside begin_row()/end_row()");
  const auto it = index.find(name);
  if (it == index.end()) misuse("set of undeclared column " + name);
  HistoryColumn& col = columns[it->second];
  if (col.is_int != is_int)
    misuse("column " + name + (col.is_int ? " holds int64: use set_int" : " holds doubles"));
  if (static_cast<std::size_t>(col.width) != width)
    misuse("column " + name + " has width " + std::to_string(col.width) + ", got " +
           std::to_string(width) + " values");
  if (col.row_set) misuse("column " + name + " set twice in one row");
  col.row_set = true;
  return col;
}

void HistoryWriter::Impl::drop_row() {
  for (HistoryColumn& col : columns) col.row_set = false;
  in_row = false;
}

void HistoryWriter::Impl::flush() {
  if (rows_pending > 0) {
    const hsize_t start_row = static_cast<hsize_t>(rows_written);
    const hsize_t n = static_cast<hsize_t>(rows_pending);
    for (HistoryColumn& col : columns) {
      const int rank = col.width > 1 ? 2 : 1;
      const hsize_t w = static_cast<hsize_t>(col.width);
      const hsize_t extent[2] = {start_row + n, w};
      const hsize_t start[2] = {start_row, 0};
      const hsize_t count[2] = {n, w};
      const hid_t ds = col.dataset.get();
      check(H5Dset_extent(ds, extent), "extend dataset " + col.name, path);
      const Handle fspace = check_id(H5Dget_space(ds), Kind::dataspace, "H5Dget_space", path);
      check(H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start, nullptr, count, nullptr),
            "H5Sselect_hyperslab " + col.name, path);
      const Handle mspace = check_id(H5Screate_simple(rank, count, nullptr), Kind::dataspace,
                                     "H5Screate_simple", path);
      const void* data = col.is_int ? static_cast<const void*>(col.pending_int.data())
                                    : static_cast<const void*>(col.pending.data());
      check(H5Dwrite(ds, col.is_int ? H5T_NATIVE_INT64 : H5T_NATIVE_DOUBLE, mspace.get(),
                     fspace.get(), H5P_DEFAULT, data),
            "write dataset " + col.name, path);
      col.pending.clear();
      col.pending_int.clear();
    }
    rows_written += rows_pending;
    rows_pending = 0;
  }
  check(H5Fflush(file.get(), H5F_SCOPE_LOCAL), "H5Fflush", path);
}

HistoryWriter::HistoryWriter(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->file = h5::create_file(path);
}

HistoryWriter::HistoryWriter(const std::string& path, AppendAfter at)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->file = h5::open_file_write(path);
  impl_->append = true;
  impl_->rows_written = at.rows;
}

HistoryWriter::HistoryWriter(HistoryWriter&&) noexcept = default;
HistoryWriter& HistoryWriter::operator=(HistoryWriter&& other) noexcept {
  if (this != &other) {
    HistoryWriter old(std::move(*this));  // its destructor closes the file we held
    impl_ = std::move(other.impl_);
  }
  return *this;
}

HistoryWriter::~HistoryWriter() {
  if (!impl_) return;
  const std::string path = impl_->path;
  try {
    close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "warning: history %s: rows may be lost: %s\n", path.c_str(), e.what());
  }
}

HistoryWriter::Impl& HistoryWriter::impl() const {
  if (!impl_) throw std::logic_error("HistoryWriter used after close() or move");
  return *impl_;
}

void HistoryWriter::add_column(const std::string& name, const std::string& units, int width) {
  impl().add(name, units, width, false);
}

void HistoryWriter::add_int_column(const std::string& name, const std::string& units) {
  impl().add(name, units, 1, true);
}

void HistoryWriter::begin_row() {
  Impl& w = impl();
  if (w.in_row) w.misuse("begin_row() inside a row");
  if (w.columns.empty()) w.misuse("begin_row() with no columns declared");
  w.in_row = true;
}

void HistoryWriter::set(const std::string& name, double value) {
  impl().settable(name, false, 1).row[0] = value;
}

void HistoryWriter::set(const std::string& name, std::span<const double> values) {
  HistoryColumn& col = impl().settable(name, false, values.size());
  std::copy(values.begin(), values.end(), col.row.begin());
}

void HistoryWriter::set_int(const std::string& name, std::int64_t value) {
  impl().settable(name, true, 1).row_int = value;
}

void HistoryWriter::end_row() {
  Impl& w = impl();
  if (!w.in_row) w.misuse("end_row() without begin_row()");
  for (const HistoryColumn& col : w.columns) {
    if (!col.row_set) {
      w.drop_row();
      w.misuse("column " + col.name + " not set in row " + std::to_string(rows()));
    }
  }
  for (HistoryColumn& col : w.columns) {
    if (col.is_int)
      col.pending_int.push_back(col.row_int);
    else
      col.pending.insert(col.pending.end(), col.row.begin(), col.row.end());
  }
  w.drop_row();
  ++w.rows_pending;
  if (w.rows_pending >= w.flush_every) w.flush();
}

void HistoryWriter::flush() { impl().flush(); }

void HistoryWriter::set_flush_every(int rows) {
  if (rows < 1) throw std::invalid_argument("history flush_every must be >= 1");
  impl().flush_every = rows;
}

void HistoryWriter::close() {
  // Taken out first: whatever happens below, the writer ends up closed.
  const std::unique_ptr<Impl> w = std::move(impl_);
  if (!w) return;
  w->drop_row();
  w->flush();
  w->columns.clear();
  w->file.close(w->path);
}

void HistoryWriter::set_attribute(const std::string& name, const std::string& value) {
  Impl& w = impl();
  write_string_attribute(w.file.get(), name, value, w.path);
}

void HistoryWriter::set_attribute(const std::string& name, double value) {
  Impl& w = impl();
  write_double_attribute(w.file.get(), name, value, w.path);
}

std::int64_t HistoryWriter::rows() const { return impl().rows_written + impl().rows_pending; }
std::int64_t HistoryWriter::rows_written() const { return impl().rows_written; }
const std::string& HistoryWriter::path() const { return impl().path; }

std::vector<double> HistoryWriter::read_column(const std::string& path, const std::string& name) {
  return read_dataset<double>(path, name, H5T_NATIVE_DOUBLE, H5T_FLOAT);
}

std::vector<std::int64_t> HistoryWriter::read_int_column(const std::string& path,
                                                         const std::string& name) {
  return read_dataset<std::int64_t>(path, name, H5T_NATIVE_INT64, H5T_INTEGER);
}

std::string HistoryWriter::read_units(const std::string& path, const std::string& name) {
  const Handle file = h5::open_file_read(path);
  return read_string_attribute_at(file.get(), name, "units", path);
}

std::string HistoryWriter::read_string_attribute(const std::string& path, const std::string& name) {
  const Handle file = h5::open_file_read(path);
  return read_string_attribute_at(file.get(), ".", name, path);
}

double HistoryWriter::read_double_attribute(const std::string& path, const std::string& name) {
  const Handle file = h5::open_file_read(path);
  const Handle attr = open_attribute(file.get(), ".", name, path);
  const Handle ftype = check_id(H5Aget_type(attr.get()), Kind::datatype, "H5Aget_type", path);
  if (H5Tget_class(ftype.get()) != H5T_FLOAT)
    throw std::runtime_error("history '" + path + "': attribute " + name + " is not a double");
  double value = 0.0;
  check(H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &value), "read attribute " + name, path);
  return value;
}

std::int64_t HistoryWriter::read_int_attribute(const std::string& path, const std::string& name) {
  const Handle file = h5::open_file_read(path);
  const Handle attr = open_attribute(file.get(), ".", name, path);
  const Handle ftype = check_id(H5Aget_type(attr.get()), Kind::datatype, "H5Aget_type", path);
  if (H5Tget_class(ftype.get()) != H5T_INTEGER)
    throw std::runtime_error("history '" + path + "': attribute " + name + " is not an integer");
  std::int64_t value = 0;
  check(H5Aread(attr.get(), H5T_NATIVE_INT64, &value), "read attribute " + name, path);
  return value;
}

bool HistoryWriter::has_attribute(const std::string& path, const std::string& name) {
  const Handle file = h5::open_file_read(path);
  return h5::check_tri(H5Aexists(file.get(), name.c_str()), "H5Aexists " + name, path);
}

std::vector<std::string> HistoryWriter::list_datasets(const std::string& path) {
  const Handle file = h5::open_file_read(path);
  std::vector<std::string> names;
  check(H5Lvisit(file.get(), H5_INDEX_NAME, H5_ITER_INC, collect_dataset, &names), "visit links",
        path);
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace dem
