#include "run/run_summary.hpp"

#include <fmt/format.h>

#include <cstdlib>

#include "protocol/compress_protocol.hpp"
#include "run/precision.hpp"

namespace dem {

// The headline results as a short terminal table.
std::string results_table(const JsonValue& results) {
  std::string out = "results:";
  auto row = [&](const char* label, const JsonValue* v, const char* unit) {
    if (!v) return;
    const std::string text = json_text(*v, -1);
    char* end = nullptr;
    const double x = std::strtod(text.c_str(), &end);
    out += end != text.c_str() ? fmt::format("\n  {:<28} {:>12.6g} {}", label, x, unit)
                               : fmt::format("\n  {:<28} {:>12} {}", label, text, unit);
  };
  row("axial strain", json_find(results, "axial_strain"), "");
  row("radial strain", json_find(results, "radial_strain"), "");
  row("volumetric strain H", json_find(results, "volumetric_strain"), "");
  row("distortional strain E", json_find(results, "distortional_strain"), "");
  if (const JsonValue* s = json_find(results, "dilation_gradient"))
    row("dilation gradient s", json_find(*s, "slope"), "");
  if (const JsonValue* m = json_find(results, "moduli")) {
    row("Young's modulus E", json_find(*m, "young_Pa"), "Pa");
    row("Poisson's ratio", json_find(*m, "poisson"), "");
    row("bulk modulus K", json_find(*m, "bulk_Pa"), "Pa");
    row("mean-field K (Eq. 5.15)", json_find(*m, "mean_field_bulk_Pa"), "Pa");
  }
  row("coordination number", json_find(results, "coordination_number"), "");
  row("bonds intact", json_find(results, "bonds_intact"), "");
  row("bonds broken", json_find(results, "bonds_broken"), "");
  return out;
}

double particle_steps_per_s(int balls, std::int64_t steps, double wall_s) {
  return wall_s > 0 ? static_cast<double>(balls) * steps / wall_s : 0.0;
}

JsonValue summary_header(const Scene& scene, Backend backend, int balls) {
  JsonValue summary = JsonValue::object();
  summary["engine_version"] = engine_version();
  summary["kokkos_version"] = kokkos_version();
  summary["backend"] = backend_name(backend);
  summary["threads"] = backend_concurrency(backend);
  summary["precision"] = built_precision();  // of state and forces; sums are double
  summary["scene"] = scene.source;
  summary["run_name"] = scene.run.name;
  summary["n_particles"] = balls;
  return summary;
}

void add_stage_summary(JsonValue& summary, const Scene& scene, Engine& engine,
                       const SpecimenBuild& built, const RunCheckpoint& start, const StageEnd& end,
                       const std::optional<SampleGauges>& gauges, const SampleSeries& series) {
  const bool interrupted = end.outcome.exit_code > 128;
  summary["status"] = end.outcome.exit_code == 0 ? "finished"
                      : interrupted              ? "interrupted"
                                                 : "unstable";
  summary["resumed"] = end.resumed;
  summary["stop_reason"] = end.outcome.message;
  JsonValue guard = JsonValue::object();
  guard["mode"] = scene.run.guard;
  JsonValue warned = JsonValue::array();
  for (const std::string& w : end.main.guard_warnings) warned.push_back(w);
  guard["warnings"] = warned;
  summary["guard"] = guard;
  summary["n_steps"] = end.steps;
  summary["timestep_s"] = engine.timestep();
  summary["timestep"] = timestep_json(end.main.timestep);
  summary["simulated_time_s"] = end.main.simulated_time;
  summary["wall_time_s"] = end.main_wall_s;
  summary["particle_steps_per_s"] =
      particle_steps_per_s(engine.ball_count(), end.steps, end.main_wall_s);
  summary["total_wall_time_s"] = end.total_wall_s;
  summary["neighbour_builds"] = engine.neighbour_builds();
  {  // Bytes the engine holds at the end (docs/performance.md, memory per ball).
    JsonValue memory = JsonValue::object();
    const double balls = static_cast<double>(engine.particles().bytes());
    const double contacts = static_cast<double>(engine.contact_bytes());
    memory["ball_arrays_bytes"] = balls;
    memory["contact_bytes"] = contacts;
    memory["bytes_per_ball"] =
        engine.ball_count() > 0 ? (balls + contacts) / engine.ball_count() : 0.0;
    summary["memory"] = memory;
  }
  summary["local_damping"] = scene.motion.local_damping;
  summary["density_scale"] = scene.material.density_scale;
  summary["specimen_source"] = built.source;
  if (end.resumed)
    for (const auto& [key, json] : start.summary) summary[key] = parse_json(json);
  else
    for (const auto& [key, json] : start.summary) summary[key] = *json_find(built.preparation, key);

  const Measurements m = engine.measure();
  JsonValue results = JsonValue::object();
  results["axial_strain"] = AxialStrainGauge(engine).available() ? end.main.axial_strain : 0.0;
  results["coordination_number"] = m.coordination;
  results["contact_count"] = m.contacts;
  results["unbalanced_force_ratio"] = m.unbalanced_ratio;
  results["mean_unbalanced_force_N"] = m.mean_unbalanced;
  results["max_unbalanced_force_N"] = m.max_unbalanced;
  results["kinetic_energy_J"] = m.kinetic_energy;
  results["bonds_intact"] = m.bonds;
  results["bonds_broken"] = m.broken_bonds;
  JsonValue walls = JsonValue::object();
  for (std::size_t w = 0; w < engine.walls().size(); ++w) {
    JsonValue wj = JsonValue::object();
    wj["stress_Pa"] = m.walls[w].stress;
    wj["contacts"] = m.walls[w].contacts;
    wj["active"] = engine.walls()[w].active;
    walls[engine.walls()[w].name] = wj;
  }
  results["walls"] = walls;
  const int top = engine.wall_index("top"), lateral = engine.wall_index("lateral");
  if (scene.run.deviator_stress > 0 && top >= 0 && lateral >= 0) {
    // Measured triaxial stresses (Eq. 7.1-7.2) from the platen and cylinder stresses.
    const double s33 = m.walls[top].stress, p = m.walls[lateral].stress;
    JsonValue t = JsonValue::object();
    t["confining_stress_Pa"] = p;
    t["axial_stress_Pa"] = s33;
    t["deviator_stress_Pa"] = s33 - p;
    t["mean_stress_Pa"] = (s33 + 2 * p) / 3;
    t["stress_ratio"] = s33 - p != 0 ? (s33 + 2 * p) / (3 * (s33 - p)) : 0.0;
    t["target_confining_stress_Pa"] = confining_stress(scene.run);
    results["triaxial"] = t;
  }
  if (gauges) series.report(results, scene);
  summary["results"] = results;
}

}  // namespace dem
