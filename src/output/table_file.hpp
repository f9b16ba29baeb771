// TableFile: an HDF5 file of fixed-size datasets written at once (a prepared specimen, a
// checkpoint), as opposed to HistoryWriter's row-by-row columns. Datasets are doubles of
// shape (n,) or (n, width), or int64 (n,), each with a "units" attribute; names may hold '/'
// to nest them in groups. Readers: HistoryWriter::read_column / read_int_column /
// read_string_attribute work on these files too. Written to `path.tmp` and renamed on
// close(), so a reader never sees a half-written file.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>

namespace dem {

class TableFile {
 public:
  explicit TableFile(const std::string& path);
  ~TableFile();  // an unclosed file is removed (its temporary), never renamed into place
  TableFile(const TableFile&) = delete;
  TableFile& operator=(const TableFile&) = delete;

  void write(const std::string& name, const std::string& units, std::span<const double> values,
             int width = 1);
  void write_int(const std::string& name, const std::string& units,
                 std::span<const std::int64_t> values, int width = 1);
  void set_attribute(const std::string& name, const std::string& value);
  // Numeric attributes (float64, int64), hashed by their bytes.
  void set_attribute(const std::string& name, double value);
  void set_attribute(const std::string& name, std::int64_t value);
  // Flushes, closes and renames the temporary file to `path`. The file gets a content hash
  // of every dataset and attribute (attributes content_hash, hashed_attributes).
  void close();

  // Recomputes a TableFile's content hash; throws std::runtime_error, naming the file, when
  // it differs (the file was changed or damaged) or cannot be read.
  static void verify(const std::string& path);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dem
