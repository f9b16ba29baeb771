#include "output/snapshot_writer.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>

#include "output/history_writer.hpp"
#include "output/json.hpp"
#include "output/table_file.hpp"

namespace dem {

namespace fs = std::filesystem;

SnapshotWriter::SnapshotWriter(const std::string& run_dir) : dir_(run_dir) {
  const fs::path snaps = fs::path(run_dir) / "snapshots";
  fs::create_directories(snaps);
  for (const auto& f : fs::directory_iterator(snaps))
    if (f.path().filename().string().rfind("snap_", 0) == 0) fs::remove(f.path());
}

SnapshotWriter::SnapshotWriter(const std::string& run_dir, int kept) : dir_(run_dir) {
  const fs::path snaps = fs::path(run_dir) / "snapshots";
  fs::create_directories(snaps);
  for (int k = 0; k < kept; ++k) {
    Entry e;
    e.file = fmt::format("snapshots/snap_{:06d}.h5", k);
    const std::string path = (fs::path(run_dir) / e.file).string();
    e.time = HistoryWriter::read_double_attribute(path, "time");
    e.step = HistoryWriter::read_int_attribute(path, "step");
    e.balls = static_cast<int>(HistoryWriter::read_column(path, "balls/radius").size());
    e.contacts = static_cast<int>(HistoryWriter::read_column(path, "contacts/shear_force").size());
    e.walls = static_cast<int>(HistoryWriter::read_column(path, "walls/radius").size());
    entries_.push_back(e);
  }
  for (const auto& f : fs::directory_iterator(snaps)) {
    const std::string name = f.path().filename().string();
    if (name.rfind("snap_", 0) == 0 && name >= fmt::format("snap_{:06d}", kept))
      fs::remove(f.path());
  }
}

void SnapshotWriter::write(const Engine& engine) {
  const std::vector<Vec3> x = engine.positions(), v = engine.velocities(),
                          w = engine.angular_velocities();
  const std::vector<double> r = engine.radii();
  const std::vector<int> clump = engine.clump_ids(), counts = engine.contact_counts();
  const auto contacts = engine.contacts();
  std::vector<double> pos, vel, spin, force, fn, fs_;
  std::vector<std::int64_t> clump_id(clump.begin(), clump.end()),
      n_contacts(counts.begin(), counts.end());
  std::vector<std::int64_t> link, bond, tension;
  for (std::size_t b = 0; b < x.size(); ++b) {
    pos.insert(pos.end(), x[b].begin(), x[b].end());
    vel.insert(vel.end(), v[b].begin(), v[b].end());
    spin.insert(spin.end(), w[b].begin(), w[b].end());
  }
  for (const auto& c : contacts) {
    double n[3], len2 = 0;
    for (int a = 0; a < 3; ++a) n[a] = x[c.j][a] - x[c.i][a], len2 += n[a] * n[a];
    const double len = std::sqrt(len2);
    double normal = 0;
    for (int a = 0; a < 3; ++a) normal += c.force[a] * (len > 0 ? n[a] / len : 0.0);
    double shear2 = 0;
    for (int a = 0; a < 3; ++a) {
      const double t = c.force[a] - normal * (len > 0 ? n[a] / len : 0.0);
      shear2 += t * t;
    }
    link.push_back(c.i), link.push_back(c.j);
    force.insert(force.end(), c.force.begin(), c.force.end());
    fn.push_back(normal);
    fs_.push_back(std::sqrt(shear2));
    bond.push_back(c.bond);
    tension.push_back(normal < 0 ? 1 : 0);
  }
  std::vector<double> wpoint, wnormal, wradius;
  std::vector<std::int64_t> wactive;
  for (const WallState& w : engine.walls()) {
    wpoint.insert(wpoint.end(), w.point.begin(), w.point.end());
    wnormal.insert(wnormal.end(), w.normal.begin(), w.normal.end());
    wradius.push_back(w.radius);
    wactive.push_back(w.active ? 1 : 0);
  }
  const Entry e{fmt::format("snapshots/snap_{:06d}.h5", entries_.size()),
                engine.time(),
                engine.step_count(),
                static_cast<int>(x.size()),
                static_cast<int>(contacts.size()),
                static_cast<int>(engine.walls().size())};
  TableFile f((fs::path(dir_) / e.file).string());
  f.write("balls/position", "m", pos, 3);
  f.write("balls/radius", "m", r);
  f.write("balls/velocity", "m/s", vel, 3);
  f.write("balls/spin", "rad/s", spin, 3);
  f.write_int("balls/clump", "1 (-1: free ball)", clump_id);
  f.write_int("balls/contacts", "1", n_contacts);
  f.write_int("contacts/connectivity", "ball index", link, 2);
  f.write("contacts/force", "N", force, 3);
  f.write("contacts/normal_force", "N (compression > 0)", fn);
  f.write("contacts/shear_force", "N", fs_);
  f.write_int("contacts/bond", "1 (0 none, 1 bonded, 2 broken, 3 removed)", bond);
  f.write_int("contacts/tension", "1", tension);
  f.write("walls/point", "m", wpoint, 3);
  f.write("walls/normal", "1", wnormal, 3);
  f.write("walls/radius", "m", wradius);
  f.write_int("walls/active", "1", wactive);
  f.set_attribute("time", e.time);
  f.set_attribute("step", e.step);
  f.close();
  entries_.push_back(e);
  write_xdmf();
}

namespace {

std::string item(const std::string& file, const std::string& path, const std::string& dims,
                 const char* type, int precision) {
  return fmt::format(
      "<DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"{}\" "
      "Format=\"HDF\">{}:/{}</DataItem>",
      dims, type, precision, file, path);
}

std::string attribute(const std::string& name, const char* kind, const char* center,
                      const std::string& data) {
  return fmt::format(
      "        <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"{}\">{}</Attribute>\n", name,
      kind, center, data);
}

}  // namespace

void SnapshotWriter::write_xdmf() const {
  std::string x =
      "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n"
      "    <Grid Name=\"run\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const Entry& e : entries_) {
    const std::string n = std::to_string(e.balls), m = std::to_string(e.contacts);
    const std::string geometry =
        fmt::format("        <Geometry GeometryType=\"XYZ\">{}</Geometry>\n",
                    item(e.file, "balls/position", n + " 3", "Float", 8));
    x += fmt::format(
        "    <Grid Name=\"step {}\" GridType=\"Collection\" CollectionType=\"Spatial\">\n", e.step);
    x += fmt::format("      <Time Value=\"{:.17g}\"/>\n", e.time);
    x += "      <Grid Name=\"balls\" GridType=\"Uniform\">\n";
    x += fmt::format(
        "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" "
        "NodesPerElement=\"1\"/>\n",
        n);
    x += geometry;
    x += attribute("radius", "Scalar", "Node", item(e.file, "balls/radius", n, "Float", 8));
    x += attribute("velocity", "Vector", "Node",
                   item(e.file, "balls/velocity", n + " 3", "Float", 8));
    x += attribute("spin", "Vector", "Node", item(e.file, "balls/spin", n + " 3", "Float", 8));
    x += attribute("clump", "Scalar", "Node", item(e.file, "balls/clump", n, "Int", 8));
    x += attribute("contacts", "Scalar", "Node", item(e.file, "balls/contacts", n, "Int", 8));
    x += "      </Grid>\n";
    if (e.contacts > 0) {
      x += "      <Grid Name=\"contacts\" GridType=\"Uniform\">\n";
      x += fmt::format(
          "        <Topology TopologyType=\"Polyline\" NumberOfElements=\"{}\" "
          "NodesPerElement=\"2\">{}</Topology>\n",
          m, item(e.file, "contacts/connectivity", m + " 2", "Int", 8));
      x += geometry;
      x += attribute("normal_force", "Scalar", "Cell",
                     item(e.file, "contacts/normal_force", m, "Float", 8));
      x += attribute("shear_force", "Scalar", "Cell",
                     item(e.file, "contacts/shear_force", m, "Float", 8));
      x += attribute("force", "Vector", "Cell",
                     item(e.file, "contacts/force", m + " 3", "Float", 8));
      x += attribute("bond", "Scalar", "Cell", item(e.file, "contacts/bond", m, "Int", 8));
      x += attribute("tension", "Scalar", "Cell", item(e.file, "contacts/tension", m, "Int", 8));
      x += "      </Grid>\n";
    }
    x += "    </Grid>\n";
  }
  x += "    </Grid>\n  </Domain>\n</Xdmf>\n";
  write_text_file_atomically((fs::path(dir_) / "snapshots.xdmf").string(), x);
}

}  // namespace dem
