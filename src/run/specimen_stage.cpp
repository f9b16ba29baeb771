#include "run/specimen_stage.hpp"

#include <fmt/format.h>

#include <chrono>
#include <stdexcept>

#include "output/specimen_file.hpp"
#include "pack/random_pack.hpp"
#include "protocol/scene_setup.hpp"
#include "protocol/timestep_choice.hpp"
#include "run/checkpoint_file.hpp"

namespace dem {

namespace {

JsonValue report_json(const SpecimenBuild& b, const Scene& scene) {
  JsonValue out = JsonValue::object();
  const PackReport& pack = b.pack;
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
  out["pack"] = pj;
  if (scene.prepare.enabled) {
    const PrepareReport& prep = b.prep;
    JsonValue sj = JsonValue::object();
    sj["isotropic_stress_Pa"] = prep.isotropic_stress;
    sj["target_stress_Pa"] = scene.prepare.target_stress;
    sj["target_stress_reached"] = prep.isotropic_stress <= scene.prepare.target_stress;
    sj["coordination_number"] = prep.coordination;
    sj["solid_fraction_spheres"] = prep.solid_fraction;
    sj["coordination_number_spheres"] = prep.sphere_coordination;
    sj["alternations"] = prep.alternations;
    sj["min_contacts_per_ball"] = prep.min_contacts_found;
    sj["balls_below_min_contacts"] = prep.balls_below_min_contacts;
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
    out["preparation"] = sj;
  }
  return out;
}

JsonValue clumps_json(const ClumpSpecimenReport& c) {
  JsonValue j = JsonValue::object();
  j["count"] = c.clumps;
  j["balls"] = c.balls;
  j["trimmed_clumps"] = c.trimmed;
  j["compaction_strain"] = c.compaction_strain;
  j["top_stress_Pa"] = c.top_stress;
  j["height_m"] = c.height;
  j["diameter_m"] = c.diameter;
  j["height_to_diameter"] = c.diameter > 0 ? c.height / c.diameter : 0.0;
  j["solid_fraction"] = c.solid_fraction;
  j["ball_coordination_number"] = c.ball_coordination;
  j["clump_coordination_number"] = c.clump_coordination;
  j["unconverged_stages"] = c.unconverged_stages;
  j["steps"] = c.steps;
  j["wall_time_s"] = c.wall_time_s;
  return j;
}

JsonValue contacts_json(const ContactStageReport& c) {
  JsonValue cj = JsonValue::object();
  cj["model"] = c.model;
  cj["film_factor"] = c.film;
  cj["bonds_made"] = c.bonds_made;
  cj["bonds_removed"] = c.bonds_removed;
  return cj;
}

}  // namespace

JsonValue timestep_json(const TimestepChoice& t) {
  JsonValue j = JsonValue::object();
  j["timestep_s"] = t.dt;
  j["critical_timestep_s"] = t.t_crit;
  j["fraction_of_critical"] = t.safety;
  j["method"] = t.method;
  j["limiting_ball"] = t.limiting_ball;
  return j;
}

namespace {

// Placed balls (docs/ball-files.md): the engine starts from them as given, no packing.
SpecimenBuild placed_specimen(const Scene& scene, const EngineSetup& setup, const Say& say) {
  SpecimenBuild b;
  const bool from_file = !scene.pack.file.empty();
  b.source = from_file ? scene.pack.file : "scene";
  b.engine = setup.engine(placed_balls(scene));
  say(fmt::format("{} placed balls ({})", b.engine->ball_count(),
                  from_file ? scene.pack.file : "[[ball]] tables"));
  b.contacts = install_contact_model(*b.engine, scene, setup.main_law);
  b.preparation = JsonValue::object();
  JsonValue pj = JsonValue::object();
  pj["balls"] = b.engine->ball_count();
  pj["source"] = from_file ? scene.pack.file : "[[ball]]";
  b.preparation["placed"] = pj;
  b.preparation["contacts"] = contacts_json(b.contacts);
  return b;
}

}  // namespace

SpecimenBuild build_specimen(const Scene& scene, const EngineSetup& setup, const Say& say) {
  if (!scene.balls.empty()) return placed_specimen(scene, setup, say);
  SpecimenBuild b;
  b.source = "scene";
  const PackRequest req = pack_request(scene);
  say(fmt::format("packing {} balls ({} region, seed {})", req.count,
                  req.region.cylinder ? "cylinder" : "periodic box", req.seed));
  b.engine = setup.engine(random_pack(req));
  Engine& engine = *b.engine;
  b.pack = grow_and_settle(engine, scene);
  say(fmt::format("pack: {} balls, solid fraction {:.4f}, coordination {:.3f}, {:.1f} s",
                  engine.ball_count(), b.pack.solid_fraction, b.pack.coordination,
                  b.pack.wall_time_s));
  if (scene.prepare.enabled) {
    say("preparing the specimen (SPEC 7: radius reduction, >= 4 contacts)");
    b.prep = prepare_specimen(engine, scene, say);
    const PrepareReport& p = b.prep;
    say(
        fmt::format("specimen: isotropic stress {:.4g} Pa after {} reductions (radius x {:.5f}), "
                    "{:.1f} % of balls had < {} contacts, {} enlargement rounds, coordination "
                    "{:.3f}, solid fraction (spheres) {:.4f}, {:.1f} s",
                    p.isotropic_stress, p.reduction.rounds, p.reduction.radius_factor,
                    100 * p.enlarge.initial_fraction, scene.prepare.min_contacts, p.enlarge.rounds,
                    p.coordination, p.solid_fraction, p.wall_time_s));
    if (p.isotropic_stress > scene.prepare.target_stress)
      say(fmt::format(
          "WARNING: the specimen's isotropic stress {:.4g} Pa is above "
          "prepare.target_stress = {:.4g} Pa after prepare.max_reductions = {} "
          "reduction/enlargement alternations; the test starts from it (summary: "
          "preparation.target_stress_reached = false)",
          p.isotropic_stress, scene.prepare.target_stress, scene.prepare.max_reductions));
    if (p.balls_below_min_contacts > 0)
      say(
          fmt::format("WARNING: {} balls have fewer than prepare.min_contacts = {} contacts after "
                      "prepare.max_enlarge_rounds = {} rounds (allowed: prepare.max_loose_fraction "
                      "= {:.4g}); summary: preparation.balls_below_min_contacts",
                      p.balls_below_min_contacts, scene.prepare.min_contacts,
                      scene.prepare.max_enlarge_rounds, scene.prepare.max_loose_fraction));
  }
  if (scene.clumps.enabled) {
    say("replacing the spheres by two-ball clumps (C1: settle, compact, release, trim)");
    ClumpSpecimenReport c;
    b.engine = make_clump_specimen(*b.engine, scene, setup, c, say);
    say(
        fmt::format("clump specimen: {} clumps ({} trimmed), H:D {:.4f}, solid fraction {:.4f}, "
                    "coordination {:.3f} (clumps) {:.3f} (balls), {:.1f} s",
                    c.clumps, c.trimmed, c.diameter > 0 ? c.height / c.diameter : 0.0,
                    c.solid_fraction, c.clump_coordination, c.ball_coordination, c.wall_time_s));
    if (c.unconverged_stages > 0)
      say(
          fmt::format("WARNING: {} C1 servo stages ended at clumps.max_stage_steps before the "
                      "servo error fell below 1 % and the pack came to rest",
                      c.unconverged_stages));
    b.clumps = c;
  }
  Engine& specimen = *b.engine;
  b.contacts = install_contact_model(specimen, scene, setup.main_law);
  if (scene.bonds.enabled)
    say(fmt::format("contacts: model {}, {} bonds made, {} removed", b.contacts.model,
                    b.contacts.bonds_made, b.contacts.bonds_removed));
  if (scene.prepare.enabled) {
    b.prep.finish = finish_specimen(specimen, scene);
    b.prep.finish_mode = scene.prepare.finish;
    say(fmt::format("specimen finished ({}): {} steps, unbalanced ratio {:.3g}{}",
                    scene.prepare.finish, b.prep.finish.steps, b.prep.finish.unbalanced_ratio,
                    b.prep.finish.reached ? "" : " (equilibrium NOT reached)"));
  }
  b.preparation = report_json(b, scene);
  b.preparation["contacts"] = contacts_json(b.contacts);
  if (b.clumps) b.preparation["clumps"] = clumps_json(*b.clumps);
  return b;
}

SpecimenBuild load_specimen(const Scene& scene, const EngineSetup& setup, const Specimen& s,
                            const std::string& path, const Say& say) {
  if (scene.clumps.enabled) throw std::invalid_argument(kNoClumpSpecimens);
  SpecimenBuild b;
  b.source = path;
  std::vector<WallState> walls = setup.walls;
  for (WallState& w : walls) {
    const SpecimenWall* found = nullptr;
    for (const SpecimenWall& sw : s.walls)
      if (sw.name == w.name) found = &sw;
    if (!found)
      throw std::invalid_argument("specimen '" + path + "' has no wall named '" + w.name +
                                  "' (the scene's walls must be those of the specimen)");
    w.point = found->point;
    w.normal = found->normal;
    w.radius = found->radius;
    w.height = found->height;
    w.active = found->active;
  }
  b.engine = setup.engine(s.balls, walls);
  Engine& engine = *b.engine;
  if (!std::holds_alternative<LinearLaw>(setup.main_law)) engine.set_ball_law(setup.main_law);
  b.contacts.model = scene.contact.model;
  b.contacts.film = scene.contact.film.enabled;
  if (scene.bonds.enabled) {
    engine.restore_bonds(s.bonds);
    b.contacts.bonds_made = engine.measure().bonds;
    if (scene.bonds.remove_fraction > 0)
      b.contacts.bonds_removed = engine.remove_bonds(scene.bonds.remove_fraction, scene.bonds.seed);
  }
  say(fmt::format("specimen {}: {} balls, {} bonds restored, {} removed", path, engine.ball_count(),
                  b.contacts.bonds_made, b.contacts.bonds_removed));
  b.preparation = JsonValue::object();
  b.preparation["specimen_file"] = path;
  b.preparation["specimen_engine_version"] = s.engine_version;
  b.preparation["specimen_preparation"] = s.preparation;
  b.preparation["contacts"] = contacts_json(b.contacts);
  return b;
}

SpecimenBuild resume_specimen(const EngineSetup& setup, const RunCheckpoint& c) {
  std::vector<WallState> walls = setup.walls;
  if (walls.size() != c.start_wall_point.size())
    throw std::invalid_argument("the checkpoint holds " +
                                std::to_string(c.start_wall_point.size()) + " walls, the scene " +
                                std::to_string(walls.size()));
  for (std::size_t w = 0; w < walls.size(); ++w) {
    walls[w].point = c.start_wall_point[w];
    walls[w].radius = c.start_wall_radius[w];
    walls[w].active = c.start_wall_active[w] != 0;
  }
  SpecimenBuild b;
  b.source = c.specimen_source;
  b.engine = setup.engine(BallInput{c.start_x, c.engine.radius}, walls);
  if (!std::holds_alternative<LinearLaw>(setup.main_law)) b.engine->set_ball_law(setup.main_law);
  b.preparation = JsonValue::object();
  for (const auto& [key, json] : c.summary) b.preparation[key] = parse_json(json);
  return b;
}

}  // namespace dem
