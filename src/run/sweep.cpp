#include "run/sweep.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include <filesystem>

#include "output/json.hpp"
#include "output/run_directory.hpp"
#include "run/memory_budget.hpp"
#include "run/precision.hpp"
#include "scene/load_scene.hpp"

namespace dem {

namespace {

Scene load(const SweepOptions& o, const std::vector<std::string>& extra) {
  std::vector<std::string> all = o.overrides;
  all.insert(all.end(), extra.begin(), extra.end());
  return o.scene_path.empty() ? load_default_scene(all) : load_scene_file(o.scene_path, all);
}

// A member whose run.precision is not this build's: `dem run` of the sibling executable on
// the same scene file and overrides (and specimen), its summary.json read back.
RunOutcome run_in_sibling(const SweepOptions& o, const SweepMember& m, const Scene& scene,
                          const RunOptions& opt) {
  std::vector<std::string> args{"run"};
  if (!o.scene_path.empty()) args.push_back(o.scene_path);
  for (const std::string& ov : o.overrides) args.insert(args.end(), {"--set", ov});
  for (const std::string& ov : m.overrides) args.insert(args.end(), {"--set", ov});
  args.insert(args.end(), {"--out", opt.out_dir});
  if (!opt.specimen.empty()) args.insert(args.end(), {"--specimen", opt.specimen});
  if (o.threads > 0) args.insert(args.end(), {"--threads", std::to_string(o.threads)});
  if (o.allow_large) args.push_back("--allow-large");
  const std::string binary = precision_binary(scene.run.precision);
  fmt::print("sweep: run.precision = \"{}\": running {}\n", scene.run.precision, binary);
  RunOutcome r;
  r.exit_code = run_process(binary, args);
  const std::string summary = opt.out_dir + "/summary.json";
  if (std::filesystem::is_regular_file(summary)) r.summary = read_json_file(summary);
  if (r.exit_code != 0) r.message = fmt::format("{} exited with status {}", binary, r.exit_code);
  return r;
}

// A directory-name-safe form of "key=value".
std::string slug(const std::string& key, const std::string& value) {
  std::string s = key + "=" + value;
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '=' ||
          c == '_'))
      c = '_';
  return s;
}

// The results of a member as CSV cells (JSON literals; empty where absent).
std::string cell(const JsonValue* v) {
  if (!v || v->is_object() || v->is_array()) return "";
  std::string s = json_text(*v, 0);
  if (s.find(',') != std::string::npos) s = "\"" + s + "\"";
  return s;
}

// wall[N].velocity and wall[N].radial_velocity act in the main stage only (SPEC 7 prepares at
// rest).
bool is_wall_velocity(const std::string& key) {
  if (key.rfind("wall[", 0) != 0) return false;
  const auto close = key.find("].");
  if (close == std::string::npos) return false;
  const std::string field = key.substr(close + 2);
  return field == "velocity" || field == "radial_velocity";
}

}  // namespace

SweepAxis parse_vary(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 >= text.size())
    throw std::invalid_argument("--vary '" + text +
                                "': expected key.path=v1,v2,... (values in TOML syntax)");
  SweepAxis a;
  a.key = text.substr(0, eq);
  std::string cur;
  int depth = 0;
  bool quoted = false;
  for (char c : text.substr(eq + 1)) {
    if (c == '"') quoted = !quoted;
    if (!quoted && c == '[') ++depth;
    if (!quoted && c == ']') --depth;
    if (c == ',' && depth == 0 && !quoted) {
      a.values.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  a.values.push_back(cur);
  for (const std::string& v : a.values)
    if (v.empty())
      throw std::invalid_argument("--vary '" + text + "': an empty value (expected v1,v2,...)");
  return a;
}

std::vector<SweepMember> sweep_members(const std::vector<SweepAxis>& axes) {
  std::vector<SweepMember> members(1);
  for (const SweepAxis& a : axes) {
    std::vector<SweepMember> next;
    for (const SweepMember& m : members)
      for (const std::string& v : a.values) {
        SweepMember n = m;
        n.overrides.push_back(a.key + "=" + v);
        n.name += (n.name.empty() ? "" : "__") + slug(a.key, v);
        next.push_back(n);
      }
    members = std::move(next);
  }
  for (std::size_t k = 0; k < members.size(); ++k)
    members[k].name = fmt::format("m{:03d}_{}", k, members[k].name);
  return members;
}

bool sweep_reuses_specimen(const std::vector<SweepAxis>& axes) {
  static const std::vector<std::string> free_tables = {"contact.", "bonds.", "motion.", "timestep.",
                                                       "neighbour."};
  static const std::vector<std::string> free_keys = {"material.friction", "material.kt",
                                                     "material.density_scale"};
  for (const SweepAxis& a : axes) {
    const bool table = std::any_of(free_tables.begin(), free_tables.end(),
                                   [&](const std::string& t) { return a.key.rfind(t, 0) == 0; });
    const bool key = std::find(free_keys.begin(), free_keys.end(), a.key) != free_keys.end();
    const bool run = a.key.rfind("run.", 0) == 0 && a.key != "run.seed";
    if (!(table || key || run || is_wall_velocity(a.key))) return false;
  }
  return true;
}

int run_sweep(const SweepOptions& o, std::vector<SweepResult>* results) {
  if (o.axes.empty()) throw std::invalid_argument("dem sweep: give at least one --vary");
  const std::vector<SweepMember> members = sweep_members(o.axes);
  // Every member's scene is validated before any output: a bad value stops the sweep here.
  std::vector<Scene> scenes;
  for (const SweepMember& m : members) scenes.push_back(load(o, m.overrides));
  const bool shared_specimen = sweep_reuses_specimen(o.axes) && load(o, {}).prepare.enabled;
  for (const Scene& s : scenes)
    if (needs_other_precision(s.run.precision)) {
      precision_binary(s.run.precision);  // throws when it is not built
      require_specimen_for_other_precision(s, shared_specimen ? "shared" : "");
    }
  for (const Scene& s : scenes)
    if (s.clumps.enabled && sweep_reuses_specimen(o.axes))
      throw std::invalid_argument(
          "dem sweep: clumps.enabled = true scenes cannot share a specimen file; vary a key "
          "that changes the specimen or run the members one by one");
  // The memory bound of every member before the first runs (issue 34, defect 9).
  for (const Scene& s : scenes) check_memory_budget(s, 0, o.allow_large);
  prepare_run_directory(o.out_dir);
  RunOptions base;
  base.allow_large = o.allow_large;
  if (sweep_reuses_specimen(o.axes) && load(o, {}).prepare.enabled) {
    base.out_dir = o.out_dir + "/specimen";
    fmt::print("sweep: {} members from one specimen ({})\n", members.size(), base.out_dir);
    prepare_scene(load(o, {}), base);
    base.specimen = base.out_dir + "/specimen.h5";
  } else {
    fmt::print("sweep: {} members, each prepares its own specimen\n", members.size());
  }
  std::string header = "member";
  for (const SweepAxis& a : o.axes) header += "," + a.key;
  header +=
      ",status,exit_code,n_particles,n_steps,simulated_time_s,wall_time_s,total_wall_time_s,"
      "particle_steps_per_s,axial_strain,radial_strain,volumetric_strain,distortional_strain,"
      "dilation_gradient,young_Pa,poisson,bulk_Pa,coordination_number,bonds_broken\n";
  std::string csv = header;
  int worst = 0;
  for (std::size_t k = 0; k < members.size(); ++k) {
    const SweepMember& m = members[k];
    fmt::print("sweep: member {} of {}: {}\n", k + 1, members.size(), m.name);
    RunOptions opt = base;
    opt.out_dir = o.out_dir + "/" + m.name;
    const RunOutcome r = needs_other_precision(scenes[k].run.precision)
                             ? run_in_sibling(o, m, scenes[k], opt)
                             : run_scene(scenes[k], opt);
    worst = std::max(worst, r.exit_code);
    const JsonValue& s = r.summary;
    csv += m.name;
    for (const std::string& ov : m.overrides) {
      std::string v = ov.substr(ov.find('=') + 1);
      csv += "," + (v.find(',') != std::string::npos ? "\"" + v + "\"" : v);
    }
    csv += "," + cell(json_at(s, {"status"})) + "," + std::to_string(r.exit_code);
    for (const char* key : {"n_particles", "n_steps", "simulated_time_s", "wall_time_s",
                            "total_wall_time_s", "particle_steps_per_s"})
      csv += "," + cell(json_at(s, {key}));
    for (const char* key :
         {"axial_strain", "radial_strain", "volumetric_strain", "distortional_strain"})
      csv += "," + cell(json_at(s, {"results", key}));
    csv += "," + cell(json_at(s, {"results", "dilation_gradient", "slope"}));
    csv += "," + cell(json_at(s, {"results", "moduli", "young_Pa"}));
    csv += "," + cell(json_at(s, {"results", "moduli", "poisson"}));
    csv += "," + cell(json_at(s, {"results", "moduli", "bulk_Pa"}));
    csv += "," + cell(json_at(s, {"results", "coordination_number"}));
    csv += "," + cell(json_at(s, {"results", "bonds_broken"})) + "\n";
    write_text_file_atomically(o.out_dir + "/sweep.csv", csv);
    if (results) results->push_back({m, opt.out_dir, r});
  }
  fmt::print("sweep: {}/sweep.csv ({} members)\n", o.out_dir, members.size());
  return worst;
}

}  // namespace dem
