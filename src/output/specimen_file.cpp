#include "output/specimen_file.hpp"

#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include "output/hdf5_handle.hpp"
#include "output/history_writer.hpp"
#include "output/specimen_validation.hpp"
#include "output/table_file.hpp"

namespace dem {

namespace {

std::vector<double> flatten(const std::vector<Vec3>& v) {
  std::vector<double> out;
  out.reserve(3 * v.size());
  for (const Vec3& a : v) out.insert(out.end(), a.begin(), a.end());
  return out;
}

}  // namespace

void write_specimen(const std::string& path, const Engine& engine, const std::string& scene,
                    const std::string& preparation, const std::string& engine_version) {
  TableFile f(path);
  f.write("balls/position", "m", flatten(engine.positions()), 3);
  f.write("balls/radius", "m", engine.radii());
  f.write("balls/velocity", "m/s", flatten(engine.velocities()), 3);
  f.write("balls/spin", "rad/s", flatten(engine.angular_velocities()), 3);
  std::vector<Vec3> point, normal;
  std::vector<double> radius, height;
  std::vector<std::int64_t> active;
  std::string names;
  for (const WallState& w : engine.walls()) {
    names += w.name + "\n";
    point.push_back(w.point);
    normal.push_back(w.normal);
    radius.push_back(w.radius);
    height.push_back(w.height);
    active.push_back(w.active ? 1 : 0);
  }
  f.write("walls/point", "m", flatten(point), 3);
  f.write("walls/normal", "1", flatten(normal), 3);
  f.write("walls/radius", "m", radius);
  f.write("walls/height", "m", height);
  f.write_int("walls/active", "1", active);
  // Bonds name their balls by index in the file's ball arrays (local order), not by global
  // id: a specimen read back numbers its balls 0..n-1 in that order.
  const std::vector<GlobalId> ids = engine.global_ids();
  std::unordered_map<GlobalId, std::int64_t> index_of;
  for (std::size_t k = 0; k < ids.size(); ++k) index_of.emplace(ids[k], k);
  std::vector<std::int64_t> bi, bj, state;
  for (const BondRecord& b : engine.bond_list()) {
    bi.push_back(index_of.at(b.gi));
    bj.push_back(index_of.at(b.gj));
    state.push_back(b.state);
  }
  f.write_int("bonds/ball_i", "1", bi);
  f.write_int("bonds/ball_j", "1", bj);
  f.write_int("bonds/state", "1 (1 bonded, 2 broken, 3 removed)", state);
  f.set_attribute("wall_names", names);
  f.set_attribute("scene", scene);
  f.set_attribute("preparation", preparation);
  f.set_attribute("engine_version", engine_version);
  f.close();
}

namespace {

// Reads a specimen's datasets with their type and shape checked, so that a damaged or
// hand-made file is refused naming the file and the dataset (exit status 2), never read
// past its end or converted silently between integers and floats.
class SpecimenReader {
 public:
  explicit SpecimenReader(const std::string& path) : path_(path) {
    try {
      file_ = h5::open_file_read(path);
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument("specimen '" + path + "': not a readable HDF5 file: " + e.what());
    }
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw std::invalid_argument("specimen '" + path_ + "': " + what);
  }

  // Rows of a dataset of shape (rows) for width 1, (rows, width) otherwise.
  std::vector<double> reals(const std::string& name, int width) {
    return read<double>(name, H5T_FLOAT, H5T_NATIVE_DOUBLE, width);
  }
  std::vector<std::int64_t> ints(const std::string& name) {
    return read<std::int64_t>(name, H5T_INTEGER, H5T_NATIVE_INT64, 1);
  }
  std::vector<Vec3> vec3s(const std::string& name) {
    const std::vector<double> v = reals(name, 3);
    std::vector<Vec3> out(v.size() / 3);
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
    return out;
  }
  std::string attribute(const std::string& name) {
    if (H5Aexists(file_.get(), name.c_str()) <= 0) fail("has no attribute " + name);
    try {
      return HistoryWriter::read_string_attribute(path_, name);
    } catch (const std::runtime_error& e) {
      fail("attribute " + name + ": " + e.what());
    }
  }
  void expect_rows(const std::string& name, std::size_t rows, std::size_t expected,
                   const std::string& of) const {
    if (rows != expected)
      fail("dataset " + name + " has " + std::to_string(rows) + " rows, expected " +
           std::to_string(expected) + " (" + of + ")");
  }

 private:
  static std::string class_name(H5T_class_t c) {
    switch (c) {
      case H5T_FLOAT:
        return "float";
      case H5T_INTEGER:
        return "integer";
      case H5T_STRING:
        return "string";
      default:
        return "HDF5 class " + std::to_string(static_cast<int>(c));
    }
  }

  bool exists(const std::string& name) const {
    // H5Lexists needs every parent group to exist: test the path one link at a time.
    for (std::size_t at = name.find('/');; at = name.find('/', at + 1)) {
      const std::string part = name.substr(0, at);
      if (H5Lexists(file_.get(), part.c_str(), H5P_DEFAULT) <= 0) return false;
      if (at == std::string::npos) return true;
    }
  }

  template <class T>
  std::vector<T> read(const std::string& name, H5T_class_t expected, hid_t mem_type, int width) {
    using h5::check_id;
    using h5::Kind;
    if (!exists(name)) fail("has no dataset " + name);
    const h5::Handle ds = check_id(H5Dopen2(file_.get(), name.c_str(), H5P_DEFAULT), Kind::dataset,
                                   "open dataset " + name, path_);
    const h5::Handle type = check_id(H5Dget_type(ds.get()), Kind::datatype, "H5Dget_type", path_);
    const H5T_class_t got = H5Tget_class(type.get());
    if (got != expected)
      fail("dataset " + name + " has type " + class_name(got) + ", expected " +
           class_name(expected));
    const h5::Handle space =
        check_id(H5Dget_space(ds.get()), Kind::dataspace, "H5Dget_space", path_);
    const int rank = H5Sget_simple_extent_ndims(space.get());
    hsize_t dims[2] = {0, 0};
    if (rank >= 1 && rank <= 2) H5Sget_simple_extent_dims(space.get(), dims, nullptr);
    const bool shaped =
        width == 1 ? rank == 1 : rank == 2 && dims[1] == static_cast<hsize_t>(width);
    if (!shaped)
      fail("dataset " + name + " has rank " + std::to_string(rank) + ", expected shape " +
           (width == 1 ? std::string("(n)") : "(n, " + std::to_string(width) + ")"));
    std::vector<T> values(static_cast<std::size_t>(dims[0]) * width);
    if (!values.empty())
      h5::check(H5Dread(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
                "read dataset " + name, path_);
    return values;
  }

  std::string path_;
  h5::Handle file_;
};

// Integrity: the content hash TableFile::close wrote over every dataset and attribute.
void verify_content_hash(SpecimenReader& in, const std::string& path) {
  in.attribute("content_hash");  // refused by name when missing
  try {
    TableFile::verify(path);
  } catch (const std::runtime_error& e) {
    in.fail(std::string("integrity check failed: ") + e.what());
  }
}

Specimen read_checked(const std::string& path) {
  SpecimenReader in(path);
  Specimen s;
  s.balls.x = in.vec3s("balls/position");
  s.balls.r = in.reals("balls/radius", 1);
  s.balls.v = in.vec3s("balls/velocity");
  s.balls.w = in.vec3s("balls/spin");
  const std::size_t n = s.balls.x.size();
  const std::string of_balls = "one per ball of balls/position";
  in.expect_rows("balls/radius", s.balls.r.size(), n, of_balls);
  in.expect_rows("balls/velocity", s.balls.v.size(), n, of_balls);
  in.expect_rows("balls/spin", s.balls.w.size(), n, of_balls);

  std::vector<std::string> names;
  std::istringstream lines(in.attribute("wall_names"));
  for (std::string name; std::getline(lines, name);) names.push_back(name);
  const auto point = in.vec3s("walls/point");
  const auto normal = in.vec3s("walls/normal");
  const auto radius = in.reals("walls/radius", 1);
  const auto height = in.reals("walls/height", 1);
  const auto active = in.ints("walls/active");
  const std::string of_walls = "one per wall of attribute wall_names";
  in.expect_rows("walls/point", point.size(), names.size(), of_walls);
  in.expect_rows("walls/normal", normal.size(), names.size(), of_walls);
  in.expect_rows("walls/radius", radius.size(), names.size(), of_walls);
  in.expect_rows("walls/height", height.size(), names.size(), of_walls);
  in.expect_rows("walls/active", active.size(), names.size(), of_walls);
  for (std::size_t w = 0; w < names.size(); ++w) {
    if (active[w] != 0 && active[w] != 1)
      in.fail("dataset walls/active row " + std::to_string(w) + ": expected 0 or 1, got " +
              std::to_string(active[w]));
    s.walls.push_back({names[w], point[w], normal[w], radius[w], height[w], active[w] != 0});
  }

  const auto bi = in.ints("bonds/ball_i");
  const auto bj = in.ints("bonds/ball_j");
  const auto st = in.ints("bonds/state");
  in.expect_rows("bonds/ball_j", bj.size(), bi.size(), "one per bond of bonds/ball_i");
  in.expect_rows("bonds/state", st.size(), bi.size(), "one per bond of bonds/ball_i");
  for (std::size_t k = 0; k < bi.size(); ++k) {
    // Ids beyond the ball count (an int) are refused before the narrowing below.
    for (const auto& [name, id] :
         {std::pair{"bonds/ball_i", bi[k]}, std::pair{"bonds/ball_j", bj[k]}})
      if (id < 0 || static_cast<std::uint64_t>(id) >= n)
        in.fail("dataset " + std::string(name) + " row " + std::to_string(k) + ": ball id " +
                std::to_string(id) + " out of range 0.." + std::to_string(n - 1));
    if (st[k] < INT32_MIN || st[k] > INT32_MAX)
      in.fail("dataset bonds/state row " + std::to_string(k) + ": got " + std::to_string(st[k]));
    s.bonds.push_back({static_cast<int>(bi[k]), static_cast<int>(bj[k]), static_cast<int>(st[k])});
  }
  s.scene = in.attribute("scene");
  s.preparation = in.attribute("preparation");
  s.engine_version = in.attribute("engine_version");
  validate_specimen(s, path);
  verify_content_hash(in, path);
  return s;
}

}  // namespace

// Every refusal is std::invalid_argument naming the specimen (exit 2), HDF5's own errors on
// a damaged file included.
Specimen read_specimen(const std::string& path) {
  h5::silence_error_printing();
  try {
    return read_checked(path);
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument("specimen '" + path + "': " + e.what());
  }
}

}  // namespace dem
