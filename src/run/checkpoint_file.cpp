#include "run/checkpoint_file.hpp"

#include <sstream>
#include <stdexcept>

#include "output/history_writer.hpp"
#include "output/table_file.hpp"

namespace dem {

namespace {

using H = HistoryWriter;

std::vector<double> flat(const std::vector<Vec3>& v) {
  std::vector<double> out;
  for (const Vec3& a : v) out.insert(out.end(), a.begin(), a.end());
  return out;
}

std::vector<Vec3> vec3s(const std::vector<double>& v) {
  std::vector<Vec3> out(v.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
  return out;
}

template <class T>
std::vector<std::int64_t> ints(const std::vector<T>& v) {
  return {v.begin(), v.end()};
}

std::string lines(const std::vector<std::string>& v) {
  std::string out;
  for (const std::string& s : v) out += s + "\n";
  return out;
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// Named arrays under `group`, listed in attribute `list` as "name width int|real" lines.
void write_named(TableFile& f, const std::string& group, const std::string& list,
                 const std::vector<NamedArray>& arrays) {
  std::vector<std::string> names;
  for (const NamedArray& a : arrays) {
    names.push_back(a.name + " " + std::to_string(a.width) + (a.is_int ? " int" : " real"));
    if (a.is_int)
      f.write_int(group + a.name, "1", a.integer);
    else
      f.write(group + a.name, "1", a.real, a.width);
  }
  f.set_attribute(list, lines(names));
}

std::vector<NamedArray> read_named(const std::string& path, const std::string& group,
                                   const std::string& list) {
  std::vector<NamedArray> out;
  for (const std::string& line : split_lines(H::read_string_attribute(path, list))) {
    std::istringstream in(line);
    NamedArray a;
    std::string kind;
    in >> a.name >> a.width >> kind;
    a.is_int = kind == "int";
    if (a.is_int)
      a.integer = H::read_int_column(path, group + a.name);
    else
      a.real = H::read_column(path, group + a.name);
    out.push_back(std::move(a));
  }
  return out;
}

void write_scalars(TableFile& f, const std::string& name, const std::vector<double>& v) {
  f.write(name, "1", v);
}

}  // namespace

void write_checkpoint(const std::string& path, const RunCheckpoint& c) {
  const EngineCheckpoint& e = c.engine;
  TableFile f(path);
  f.write("balls/position", "m", flat(e.x), 3);
  f.write("balls/velocity", "m/s", flat(e.v), 3);
  f.write("balls/spin", "rad/s", flat(e.w), 3);
  f.write("balls/position_at_build", "m", flat(e.x_ref), 3);
  f.write("balls/force", "N", flat(e.f), 3);
  f.write("balls/moment", "N m", flat(e.m), 3);
  f.write("balls/radius", "m", e.radius);
  f.write_int("balls/gid", "1", e.gid);
  f.write_int("balls/clump", "1", e.body);
  f.write("balls/member_mass_share", "1", e.member_mass_share);
  f.set_attribute("wall_names", lines(e.wall_names));
  f.write("walls/point", "m", flat(e.wall_point), 3);
  f.write("walls/velocity", "m/s", flat(e.wall_velocity), 3);
  f.write("walls/radius", "m", e.wall_radius);
  f.write("walls/radial_velocity", "m/s", e.wall_radial_velocity);
  f.write_int("walls/active", "1", ints(e.wall_active));
  std::vector<Vec3> shear;
  for (const auto& s : e.wall_shear) shear.insert(shear.end(), s.begin(), s.end());
  f.write("walls/shear", "N", flat(shear), 3);
  std::vector<Vec3> wforce;
  for (const auto& s : e.wall_force) wforce.insert(wforce.end(), s.begin(), s.end());
  f.write("walls/ball_force", "N", flat(wforce), 3);
  f.write_int("contacts/pairs/offset", "1", e.contacts.offset);
  f.write_int("contacts/pairs/first", "1", e.contacts.first);
  f.write_int("contacts/pairs/second", "1", e.contacts.second);
  f.write("contacts/pairs/overlap", "m", e.contacts.overlap);
  write_named(f, "contacts/history/", "contact_history", e.contacts.history);
  write_named(f, "clumps/", "clump_arrays", e.clumps);
  std::vector<std::int64_t> key_i, key_j, states;
  for (const auto& [k, s] : e.bond_memory) {
    key_i.push_back(static_cast<std::int64_t>(k.lo));
    key_j.push_back(static_cast<std::int64_t>(k.hi));
    states.push_back(s);
  }
  f.write_int("bonds/memory_ball_i", "1", key_i);
  f.write_int("bonds/memory_ball_j", "1", key_j);
  f.write_int("bonds/memory_state", "1", states);
  std::vector<double> btime, bpos;
  std::vector<std::int64_t> bi, bj, bmode;
  for (const BreakEvent& b : e.breaks) {
    btime.push_back(b.time);
    bi.push_back(b.gi);
    bj.push_back(b.gj);
    bmode.push_back(b.mode);
    bpos.insert(bpos.end(),
                {static_cast<double>(b.x), static_cast<double>(b.y), static_cast<double>(b.z)});
  }
  f.write("breaks/time", "s", btime);
  f.write_int("breaks/ball_i", "1", bi);
  f.write_int("breaks/ball_j", "1", bj);
  f.write_int("breaks/mode", "1", bmode);
  f.write("breaks/position", "m", bpos, 3);
  write_scalars(
      f, "engine/reals",
      {e.box_lo[0], e.box_lo[1], e.box_lo[2], e.box_length[0], e.box_length[1], e.box_length[2],
       e.time, e.timestep, e.growth_since_build, e.local_damping, e.friction});
  f.write_int("engine/ints", "1",
              std::vector<std::int64_t>{e.step, e.builds, e.bonds_beyond_cutoff,
                                        e.rebuild_pending ? 1 : 0});

  const MainStageState& s = c.stage;
  write_scalars(f, "stage/reals",
                {s.start_time, s.length0, s.slowest, s.timestep.dt, s.timestep.t_crit,
                 s.timestep.safety, s.energy_start, s.work.net, s.work.absolute, s.initial_dt});
  f.write("stage/protocol_state", "1", s.protocol);  // Protocol::state, its own order
  f.write("stage/recent_time", "s", s.recent_time);
  f.write("stage/recent_strain", "1", s.recent_strain);
  f.write("stage/work_load", "N", s.work.load);
  f.write("stage/work_coordinate", "m", s.work.coordinate);
  f.write_int("stage/ints", "1",
              std::vector<std::int64_t>{s.done, s.recorded_at, s.start_step, s.guard_records,
                                        s.timestep.limiting_ball, s.load_on ? 1 : 0});
  f.write("stage/guard_recent", "J", s.guard_recent);
  f.set_attribute("stage_failure", s.failure);
  f.set_attribute("stage_timestep_method", s.timestep.method);

  f.write("start/position", "m", flat(c.start_x), 3);
  f.write("start/wall_point", "m", flat(c.start_wall_point), 3);
  f.write("start/wall_radius", "m", c.start_wall_radius);
  f.write_int("start/wall_active", "1", ints(c.start_wall_active));
  f.write_int(
      "run/ints", "1",
      std::vector<std::int64_t>{c.history_rows, c.break_rows, c.snapshots, c.next_snapshot});
  write_scalars(f, "run/reals", {c.main_wall_s, c.total_wall_s});
  std::vector<std::string> keys_list;
  for (const auto& [key, json] : c.summary) {
    keys_list.push_back(key);
    f.set_attribute("summary_" + key, json);
  }
  f.set_attribute("summary_keys", lines(keys_list));
  f.set_attribute("specimen_source", c.specimen_source);
  f.set_attribute("scene", c.scene);
  f.set_attribute("engine_version", c.engine_version);
  f.close();
}

RunCheckpoint read_checkpoint(const std::string& path) {
  TableFile::verify(path);
  RunCheckpoint c;
  EngineCheckpoint& e = c.engine;
  auto real = [&](const std::string& name) { return H::read_column(path, name); };
  auto integer = [&](const std::string& name) { return H::read_int_column(path, name); };
  auto attr = [&](const std::string& name) { return H::read_string_attribute(path, name); };
  // A dataset of a fixed number of values (the scalars of one part).
  auto sized = [&](auto values, const std::string& name, std::size_t size) {
    if (values.size() != size)
      throw std::runtime_error("checkpoint '" + path + "': " + name + " holds " +
                               std::to_string(values.size()) + " values, not " +
                               std::to_string(size));
    return values;
  };
  auto fixed_reals = [&](const std::string& name, std::size_t n) {
    return sized(real(name), name, n);
  };
  auto fixed_ints = [&](const std::string& name, std::size_t n) {
    return sized(integer(name), name, n);
  };
  e.x = vec3s(real("balls/position"));
  e.v = vec3s(real("balls/velocity"));
  e.w = vec3s(real("balls/spin"));
  e.x_ref = vec3s(real("balls/position_at_build"));
  e.f = vec3s(real("balls/force"));
  e.m = vec3s(real("balls/moment"));
  e.radius = real("balls/radius");
  e.gid = integer("balls/gid");
  e.body = integer("balls/clump");
  e.member_mass_share = real("balls/member_mass_share");
  e.wall_names = split_lines(attr("wall_names"));
  const std::size_t walls = e.wall_names.size();
  e.wall_point = vec3s(real("walls/point"));
  e.wall_velocity = vec3s(real("walls/velocity"));
  e.wall_radius = real("walls/radius");
  e.wall_radial_velocity = real("walls/radial_velocity");
  for (std::int64_t a : integer("walls/active")) e.wall_active.push_back(static_cast<int>(a));
  const std::vector<Vec3> shear = vec3s(real("walls/shear"));
  if (e.wall_point.size() != walls || e.wall_radius.size() != walls ||
      e.wall_active.size() != walls || shear.size() != walls * e.x.size())
    throw std::runtime_error("checkpoint '" + path + "': wall datasets do not match its " +
                             std::to_string(walls) + " walls");
  const std::vector<Vec3> wforce = vec3s(real("walls/ball_force"));
  if (wforce.size() != shear.size())
    throw std::runtime_error("checkpoint '" + path + "': walls/ball_force does not match");
  for (std::size_t w = 0; w < walls; ++w) {
    e.wall_shear.emplace_back(shear.begin() + w * e.x.size(), shear.begin() + (w + 1) * e.x.size());
    e.wall_force.emplace_back(wforce.begin() + w * e.x.size(),
                              wforce.begin() + (w + 1) * e.x.size());
  }
  e.contacts.offset = integer("contacts/pairs/offset");
  e.contacts.first = integer("contacts/pairs/first");
  e.contacts.second = integer("contacts/pairs/second");
  e.contacts.overlap = real("contacts/pairs/overlap");
  e.contacts.history = read_named(path, "contacts/history/", "contact_history");
  e.clumps = read_named(path, "clumps/", "clump_arrays");
  const auto key_i = integer("bonds/memory_ball_i"), key_j = integer("bonds/memory_ball_j"),
             states = integer("bonds/memory_state");
  if (key_i.size() != key_j.size() || key_i.size() != states.size())
    throw std::runtime_error("checkpoint '" + path +
                             "': bonds/memory_ball_i, memory_ball_j and memory_state differ in "
                             "length");
  for (std::size_t k = 0; k < states.size(); ++k)
    e.bond_memory.emplace_back(pair_key(key_i[k], key_j[k]), static_cast<int>(states[k]));
  const auto btime = real("breaks/time");
  const auto bi = integer("breaks/ball_i"), bj = integer("breaks/ball_j"),
             bmode = integer("breaks/mode");
  const auto bpos = real("breaks/position");
  for (std::size_t k = 0; k < btime.size(); ++k) {
    BreakEvent b;
    b.time = btime[k];
    b.gi = bi[k];
    b.gj = bj[k];
    b.mode = static_cast<int>(bmode[k]);
    b.x = static_cast<Real>(bpos[3 * k]);
    b.y = static_cast<Real>(bpos[3 * k + 1]);
    b.z = static_cast<Real>(bpos[3 * k + 2]);
    e.breaks.push_back(b);
  }
  const auto er = fixed_reals("engine/reals", 11);
  const auto ei = fixed_ints("engine/ints", 4);
  e.box_lo = {er[0], er[1], er[2]};
  e.box_length = {er[3], er[4], er[5]};
  e.time = er[6];
  e.timestep = er[7];
  e.growth_since_build = er[8];
  e.local_damping = er[9];
  e.friction = er[10];
  e.step = ei[0];
  e.builds = ei[1];
  e.bonds_beyond_cutoff = static_cast<int>(ei[2]);
  e.rebuild_pending = ei[3] != 0;

  MainStageState& s = c.stage;
  // (Checkpoints of earlier layouts lack bonds/memory_ball_i and stage/protocol_state and are
  // refused there: no older stage layout is read.)
  const auto sr = fixed_reals("stage/reals", 10);
  const auto si = fixed_ints("stage/ints", 6);
  s.start_time = sr[0];
  s.length0 = sr[1];
  s.recent_time = real("stage/recent_time");
  s.recent_strain = real("stage/recent_strain");
  s.slowest = sr[2];
  s.timestep.dt = sr[3];
  s.timestep.t_crit = sr[4];
  s.timestep.safety = sr[5];
  s.protocol = real("stage/protocol_state");
  s.energy_start = sr[6];
  s.work.net = sr[7];
  s.work.absolute = sr[8];
  s.initial_dt = sr[9];
  s.work.load = real("stage/work_load");
  s.work.coordinate = real("stage/work_coordinate");
  s.done = si[0];
  s.recorded_at = si[1];
  s.start_step = si[2];
  s.guard_records = static_cast<int>(si[3]);
  s.timestep.limiting_ball = static_cast<int>(si[4]);
  s.load_on = si[5] != 0;
  s.guard_recent = real("stage/guard_recent");
  s.failure = attr("stage_failure");
  s.timestep.method = attr("stage_timestep_method");

  c.start_x = vec3s(real("start/position"));
  c.start_wall_point = vec3s(real("start/wall_point"));
  c.start_wall_radius = real("start/wall_radius");
  for (std::int64_t a : integer("start/wall_active"))
    c.start_wall_active.push_back(static_cast<int>(a));
  const auto ri = fixed_ints("run/ints", 4);
  const auto rr = fixed_reals("run/reals", 2);
  c.history_rows = ri[0];
  c.break_rows = ri[1];
  c.snapshots = ri[2];
  c.next_snapshot = ri[3];
  c.main_wall_s = rr[0];
  c.total_wall_s = rr[1];
  for (const std::string& key : split_lines(attr("summary_keys")))
    c.summary.emplace_back(key, attr("summary_" + key));
  c.specimen_source = attr("specimen_source");
  c.scene = attr("scene");
  c.engine_version = attr("engine_version");
  return c;
}

}  // namespace dem
