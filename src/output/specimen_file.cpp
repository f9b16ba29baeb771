#include "output/specimen_file.hpp"

#include <sstream>
#include <stdexcept>

#include "output/history_writer.hpp"
#include "output/table_file.hpp"

namespace dem {

namespace {

std::vector<double> flatten(const std::vector<Vec3>& v) {
  std::vector<double> out;
  out.reserve(3 * v.size());
  for (const Vec3& a : v) out.insert(out.end(), a.begin(), a.end());
  return out;
}

std::vector<Vec3> unflatten(const std::vector<double>& v, const std::string& what) {
  if (v.size() % 3 != 0) throw std::runtime_error("specimen: " + what + " is not (n, 3)");
  std::vector<Vec3> out(v.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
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
  std::vector<std::int64_t> bi, bj, state;
  for (const BondRecord& b : engine.bond_list()) {
    bi.push_back(b.gi);
    bj.push_back(b.gj);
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

Specimen read_specimen(const std::string& path) {
  using H = HistoryWriter;
  Specimen s;
  s.balls.x = unflatten(H::read_column(path, "balls/position"), "balls/position");
  s.balls.r = H::read_column(path, "balls/radius");
  s.balls.v = unflatten(H::read_column(path, "balls/velocity"), "balls/velocity");
  s.balls.w = unflatten(H::read_column(path, "balls/spin"), "balls/spin");
  if (s.balls.r.size() != s.balls.x.size() || s.balls.v.size() != s.balls.x.size() ||
      s.balls.w.size() != s.balls.x.size())
    throw std::runtime_error("specimen '" + path + "': ball datasets differ in length");
  std::istringstream names(H::read_string_attribute(path, "wall_names"));
  const auto point = unflatten(H::read_column(path, "walls/point"), "walls/point");
  const auto normal = unflatten(H::read_column(path, "walls/normal"), "walls/normal");
  const auto radius = H::read_column(path, "walls/radius");
  const auto height = H::read_column(path, "walls/height");
  const auto active = H::read_int_column(path, "walls/active");
  std::string name;
  for (std::size_t w = 0; std::getline(names, name); ++w) {
    if (w >= point.size()) throw std::runtime_error("specimen '" + path + "': wall datasets short");
    s.walls.push_back({name, point[w], normal[w], radius[w], height[w], active[w] != 0});
  }
  const auto bi = H::read_int_column(path, "bonds/ball_i");
  const auto bj = H::read_int_column(path, "bonds/ball_j");
  const auto st = H::read_int_column(path, "bonds/state");
  for (std::size_t k = 0; k < bi.size() && k < bj.size() && k < st.size(); ++k)
    s.bonds.push_back({static_cast<int>(bi[k]), static_cast<int>(bj[k]), static_cast<int>(st[k])});
  s.scene = H::read_string_attribute(path, "scene");
  s.preparation = H::read_string_attribute(path, "preparation");
  s.engine_version = H::read_string_attribute(path, "engine_version");
  return s;
}

}  // namespace dem
