#include "run/run_scene.hpp"

#include <fmt/format.h>

#include <chrono>
#include <optional>

#include "dem_version.hpp"
#include "engine/engine.hpp"
#include "output/history_writer.hpp"
#include "output/run_directory.hpp"
#include "pack/random_pack.hpp"
#include "protocol/compress.hpp"
#include "protocol/contact_stage.hpp"
#include "protocol/pack_stage.hpp"
#include "protocol/prepare_stage.hpp"
#include "protocol/scene_setup.hpp"
#include "scene/show_scene.hpp"

namespace dem {

std::string engine_version() {
  return std::string(DEM_VERSION_STRING) + " (" + DEM_GIT_DESCRIBE + ")";
}

std::string kokkos_version() {
  return fmt::format("{}.{}.{}", KOKKOS_VERSION / 10000, KOKKOS_VERSION / 100 % 100,
                     KOKKOS_VERSION % 100);
}

namespace {

// Declares the history columns for the engine's walls and box.
void declare_columns(HistoryWriter& h, const Engine& e) {
  h.add_column("time", "s");
  h.add_int_column("step", "1");
  h.add_column("timestep", "s");
  h.add_column("kinetic_energy", "J");
  h.add_column("stored_energy", "J");
  h.add_column("unbalanced_force_ratio", "1");
  h.add_column("mean_unbalanced_force", "N");
  h.add_int_column("contact_count", "1");
  h.add_column("coordination_number", "1");
  h.add_column("axial_strain", "1");
  h.add_int_column("bonds/intact", "1");
  h.add_int_column("bonds/broken", "1");
  h.add_int_column("bonds/removed", "1");
  for (const WallState& w : e.walls()) {
    const std::string g = "walls/" + w.name + "/";
    h.add_column(g + "position", "m", 3);
    h.add_column(g + "force", "N", 3);
    h.add_column(g + "stress", "Pa");
    h.add_int_column(g + "contacts", "1");
    if (w.type == kCylinder) h.add_column(g + "radius", "m");
  }
  h.add_column("box/length", "m", 3);
}

void write_row(HistoryWriter& h, const Engine& e, const Measurements& m, double strain) {
  h.begin_row();
  h.set("time", e.time());
  h.set_int("step", e.step_count());
  h.set("timestep", e.timestep());
  h.set("kinetic_energy", m.kinetic_energy);
  h.set("stored_energy", m.stored_energy);
  h.set("unbalanced_force_ratio", m.unbalanced_ratio);
  h.set("mean_unbalanced_force", m.mean_unbalanced);
  h.set_int("contact_count", m.contacts);
  h.set("coordination_number", m.coordination);
  h.set("axial_strain", strain);
  h.set_int("bonds/intact", m.bonds);
  h.set_int("bonds/broken", m.broken_bonds);
  h.set_int("bonds/removed", m.removed_bonds);
  for (std::size_t w = 0; w < e.walls().size(); ++w) {
    const WallState& ws = e.walls()[w];
    const std::string g = "walls/" + ws.name + "/";
    h.set(g + "position", std::span<const double>(ws.point));
    h.set(g + "force", std::span<const double>(m.walls[w].force));
    h.set(g + "stress", m.walls[w].stress);
    h.set_int(g + "contacts", m.walls[w].contacts);
    if (ws.type == kCylinder) h.set(g + "radius", ws.radius);
  }
  const Vec3 len = e.box_length();
  h.set("box/length", std::span<const double>(len));
  h.end_row();
}

// breaks.h5: one row per broken bond (SPEC 5.3), appended as the run goes.
class BreakRecorder {
 public:
  explicit BreakRecorder(const std::string& path) : out_(path) {
    out_.add_column("time", "s");
    out_.add_int_column("ball_i", "1");
    out_.add_int_column("ball_j", "1");
    out_.add_column("position", "m", 3);
    out_.add_int_column("mode", "1");
    out_.set_attribute("mode", "1: tensile failure (phi_n), 2: shear failure (phi_s)");
    out_.set_attribute("ball_ids", "global ball ids (the pack order), smaller first");
  }
  void append(const Engine& e) {
    const auto& all = e.breaks();
    for (; written_ < all.size(); ++written_) {
      const BreakEvent& b = all[written_];
      out_.begin_row();
      out_.set("time", b.time);
      out_.set_int("ball_i", b.gi);
      out_.set_int("ball_j", b.gj);
      const double x[3] = {b.x, b.y, b.z};
      out_.set("position", std::span<const double>(x, 3));
      out_.set_int("mode", b.mode);
      out_.end_row();
    }
  }
  void flush() { out_.flush(); }

 private:
  HistoryWriter out_;
  std::size_t written_ = 0;
};

JsonValue timestep_json(const TimestepChoice& t) {
  JsonValue j = JsonValue::object();
  j["timestep_s"] = t.dt;
  j["critical_timestep_s"] = t.t_crit;
  j["fraction_of_critical"] = t.safety;
  j["method"] = t.method;
  j["limiting_ball"] = t.limiting_ball;
  return j;
}

}  // namespace

RunOutcome run_scene(const Scene& scene, const RunOptions& opt) {
  const Backend backend = parse_backend(scene.run.backend);
  const std::string history_path = opt.out_dir + "/history.h5";
  const std::string summary_path = opt.out_dir + "/summary.json";
  auto say = [&](const std::string& line) {
    if (opt.verbose) fmt::print("{}\n", line);
  };

  const auto t0 = std::chrono::steady_clock::now();
  const PackRequest req = pack_request(scene);
  say(fmt::format("packing {} balls ({} region, seed {})", req.count,
                  req.region.cylinder ? "cylinder" : "periodic box", req.seed));
  Engine engine(engine_settings(scene, backend), random_pack(req), scene_walls(scene));
  const PackReport pack = grow_and_settle(engine, scene);
  say(fmt::format("pack: {} balls, solid fraction {:.4f}, coordination {:.3f}, {:.1f} s",
                  engine.ball_count(), pack.solid_fraction, pack.coordination, pack.wall_time_s));
  PrepareReport prep;
  if (scene.prepare.enabled) {
    say("preparing the specimen (SPEC 7: radius reduction, >= 4 contacts)");
    prep = prepare_specimen(engine, scene);
    say(
        fmt::format("specimen: isotropic stress {:.4g} Pa after {} reductions (radius x {:.5f}), "
                    "{:.1f} % of balls had < {} contacts, {} enlargement rounds, coordination "
                    "{:.3f}, {:.1f} s",
                    prep.isotropic_stress, prep.reduction.rounds, prep.reduction.radius_factor,
                    100 * prep.enlarge.initial_fraction, scene.prepare.min_contacts,
                    prep.enlarge.rounds, prep.coordination, prep.wall_time_s));
  }
  const ContactStageReport contacts = install_contact_model(engine, scene);
  if (scene.bonds.enabled)
    say(fmt::format("contacts: model {}, {} bonds made, {} removed", contacts.model,
                    contacts.bonds_made, contacts.bonds_removed));
  if (scene.prepare.enabled) {
    prep.finish = finish_specimen(engine, scene);
    prep.finish_mode = scene.prepare.finish;
    say(fmt::format("specimen finished ({}): {} steps, unbalanced ratio {:.3g}{}",
                    scene.prepare.finish, prep.finish.steps, prep.finish.unbalanced_ratio,
                    prep.finish.reached ? "" : " (equilibrium NOT reached)"));
  }
  // A fixed timestep above the critical one is bad input: refuse it before any output.
  choose_timestep(engine, scene.timestep, false);
  prepare_run_directory(opt.out_dir);
  HistoryWriter history(history_path);
  declare_columns(history, engine);
  std::optional<BreakRecorder> breaks;
  if (scene.bonds.enabled) breaks.emplace(opt.out_dir + "/breaks.h5");
  history.set_attribute("engine_version", engine_version());
  history.set_attribute("scene", show_scene(scene));

  JsonValue summary = JsonValue::object();
  summary["engine_version"] = engine_version();
  summary["kokkos_version"] = kokkos_version();
  summary["backend"] = backend_name(backend);
  summary["threads"] = backend_concurrency(backend);
  summary["scene"] = scene.source;
  summary["run_name"] = scene.run.name;
  summary["n_particles"] = engine.ball_count();

  RunOutcome outcome;
  MainStageReport main;
  const std::int64_t steps_before = engine.step_count();
  const auto t1 = std::chrono::steady_clock::now();
  std::int64_t main_steps = 0;
  try {
    main = run_main_stage(engine, scene, [&](Engine& e, const Measurements& m, double strain) {
      write_row(history, e, m, strain);
      if (breaks) breaks->append(e);
    });
    main_steps = main.steps;
    outcome.message = main.stop_reason;
  } catch (const UnstableRun& err) {
    outcome.exit_code = 3;
    outcome.message = err.what();
    main_steps = engine.step_count() - steps_before;
  }
  if (breaks) {
    breaks->append(engine);
    breaks->flush();
  }
  history.flush();
  const double main_wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  const double total_wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  summary["status"] = outcome.exit_code == 0 ? "finished" : "unstable";
  summary["stop_reason"] = outcome.message;
  summary["n_steps"] = main_steps;
  summary["timestep_s"] = engine.timestep();
  summary["timestep"] = timestep_json(main.timestep);
  summary["simulated_time_s"] = main.simulated_time;
  summary["wall_time_s"] = main_wall;
  const double pps =
      main_wall > 0 ? static_cast<double>(engine.ball_count()) * main_steps / main_wall : 0.0;
  summary["particle_steps_per_s"] = pps;
  summary["total_wall_time_s"] = total_wall;
  summary["neighbour_builds"] = engine.neighbour_builds();
  summary["local_damping"] = scene.motion.local_damping;
  summary["density_scale"] = scene.material.density_scale;
  JsonValue pj = JsonValue::object();
  pj["balls"] = pack.balls;
  pj["grow_steps"] = pack.grow_steps;
  pj["settle_steps"] = pack.settle_steps;
  pj["local_damping"] = scene.pack.local_damping;
  pj["solid_fraction_region"] = pack.solid_fraction;
  pj["coordination_number"] = pack.coordination;
  pj["unbalanced_force_ratio"] = pack.unbalanced_ratio;
  pj["wall_time_s"] = pack.wall_time_s;
  pj["timestep"] = timestep_json(pack.timestep);
  summary["pack"] = pj;
  JsonValue cj = JsonValue::object();
  cj["model"] = contacts.model;
  cj["film_factor"] = contacts.film;
  cj["bonds_made"] = contacts.bonds_made;
  cj["bonds_removed"] = contacts.bonds_removed;
  summary["contacts"] = cj;
  if (scene.prepare.enabled) {
    JsonValue sj = JsonValue::object();
    sj["isotropic_stress_Pa"] = prep.isotropic_stress;
    sj["target_stress_Pa"] = scene.prepare.target_stress;
    sj["coordination_number"] = prep.coordination;
    sj["min_contacts_per_ball"] = prep.min_contacts_found;
    sj["fraction_below_min_contacts"] = prep.enlarge.initial_fraction;
    sj["radius_reductions"] = prep.reduction.rounds;
    sj["radius_factor"] = prep.reduction.radius_factor;
    sj["stress_before_reduction_Pa"] = prep.reduction.stress_before;
    sj["enlarge_rounds"] = prep.enlarge.rounds;
    sj["steps"] = prep.reduction.steps + prep.enlarge.steps + prep.finish.steps;
    sj["finish"] = prep.finish_mode;
    sj["finish_unbalanced_ratio"] = prep.finish.unbalanced_ratio;
    sj["finish_equilibrium_reached"] = prep.finish.reached;
    sj["equilibrium_ratio"] = scene.prepare.equilibrium_ratio;
    sj["wall_time_s"] = prep.wall_time_s;
    summary["preparation"] = sj;
  }

  const Measurements m = engine.measure();
  JsonValue results = JsonValue::object();
  results["axial_strain"] = AxialStrainGauge(engine).available() ? main.axial_strain : 0.0;
  results["coordination_number"] = m.coordination;
  results["contact_count"] = m.contacts;
  results["unbalanced_force_ratio"] = m.unbalanced_ratio;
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
  summary["results"] = results;
  write_json_file_atomically(summary_path, summary);
  say(fmt::format("{}: {} steps of {:.4g} s in {:.2f} s ({:.3g} particle-steps/s); {}",
                  outcome.exit_code == 0 ? "finished" : "STOPPED", main_steps, engine.timestep(),
                  main_wall, pps, outcome.message));
  outcome.summary = summary;
  return outcome;
}

}  // namespace dem
