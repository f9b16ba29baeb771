// HistoryWriter: the run history (history.h5), one extendible chunked dataset per column,
// written row by row. Rows are buffered and written every `flush_every` rows, by flush() and
// by the destructor; each flush ends with H5Fflush so an interrupted run keeps every row
// flushed so far and the file can be read while the run goes on. Host-only; HDF5 stays out
// of this header so engine code including it does not see the C API.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace dem {

class HistoryWriter {
 public:
  // Creates (truncates) the file at `path`.
  explicit HistoryWriter(const std::string& path);
  // Opens an existing history to go on after its first `rows` rows (a resumed run; rows
  // after those are dropped). Columns are declared as for a new file and must exist there.
  struct AppendAfter {
    std::int64_t rows = 0;
  };
  HistoryWriter(const std::string& path, AppendAfter at);
  HistoryWriter(HistoryWriter&&) noexcept;
  HistoryWriter& operator=(HistoryWriter&&) noexcept;
  // Flushes buffered rows; an unfinished row is dropped. Errors go to stderr: call close()
  // to see them as exceptions.
  ~HistoryWriter();

  // Declares a column before the first row. `name` may hold '/' to nest it in groups
  // ("walls/top/position"); `units` becomes the dataset's string attribute "units".
  // width 1: doubles of shape (n,); width > 1: shape (n, width).
  void add_column(const std::string& name, const std::string& units, int width = 1);
  // An int64 column of shape (n,), e.g. "step".
  void add_int_column(const std::string& name, const std::string& units);

  // One row: begin_row(), then every column set exactly once, then end_row(). end_row()
  // throws, naming the column, if one was not set (the incomplete row is dropped).
  void begin_row();
  void set(const std::string& name, double value);
  void set(const std::string& name, std::span<const double> values);  // size == width
  void set_int(const std::string& name, std::int64_t value);
  void end_row();

  // Writes the buffered rows, extends the datasets and flushes the file to disk.
  void flush();
  void set_flush_every(int rows);  // >= 1; default 16
  // Flushes and closes the file; the writer is unusable afterwards.
  void close();

  // File-level (root group) attributes; setting a name again replaces it.
  void set_attribute(const std::string& name, const std::string& value);
  void set_attribute(const std::string& name, double value);

  std::int64_t rows() const;          // rows ended so far (written or buffered)
  std::int64_t rows_written() const;  // rows in the file
  const std::string& path() const;

  // Readers for tests and tools; the data come back bit for bit (2-D columns row-major).
  static std::vector<double> read_column(const std::string& path, const std::string& name);
  static std::vector<std::int64_t> read_int_column(const std::string& path,
                                                   const std::string& name);
  static std::string read_units(const std::string& path, const std::string& name);
  static std::string read_string_attribute(const std::string& path, const std::string& name);
  static double read_double_attribute(const std::string& path, const std::string& name);
  static std::int64_t read_int_attribute(const std::string& path, const std::string& name);
  static bool has_attribute(const std::string& path, const std::string& name);
  // Every dataset's path, without the leading '/', sorted.
  static std::vector<std::string> list_datasets(const std::string& path);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Impl& impl() const;
};

}  // namespace dem
