// Specimen preparation after packing (SPEC 7, steps 4-6 and 8), each step its own function
// with its own stopping criterion and report. Step 7 (bond every contact, switch to the
// test contact model) is install_contact_model (protocol/contact_stage.hpp), between
// prepare_specimen and finish_specimen.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "engine/engine.hpp"
#include "scene/scene.hpp"

namespace dem {

// Receives one progress line per preparation round (may be empty: no progress).
using PrepareLog = std::function<void(const std::string&)>;

// Equilibrium criterion (SPEC 7): mean unbalanced force / mean contact force <= ratio,
// checked every check_every steps, at most max_steps.
struct EquilibriumReport {
  std::int64_t steps = 0;
  double unbalanced_ratio = 0;
  bool reached = false;
};
// `give_up`, checked with the equilibrium, ends the settling early (reached stays false).
EquilibriumReport settle_to_equilibrium(Engine& engine, const PrepareSettings& p,
                                        const std::function<bool()>& give_up = {});

// Isotropic stress from the walls: total normal load / total area of the active walls.
double isotropic_wall_stress(Engine& engine);

struct ReductionReport {
  int rounds = 0;
  double radius_factor = 1;  // product of the reductions
  double stress_before = 0;  // Pa
  double stress_after = 0;   // Pa
  std::int64_t steps = 0;
};
// Step 5: shrinks every radius uniformly and re-equilibrates until the isotropic stress is
// at most p.target_stress. Throws std::runtime_error naming prepare.max_reductions when the
// target is not reached in time.
ReductionReport reduce_to_target_stress(Engine& engine, const PrepareSettings& p,
                                        const PrepareLog& log = {});

struct EnlargeReport {
  int rounds = 0;
  double initial_fraction = 0;  // balls with fewer than min_contacts before step 6
  int enlarged = 0;             // enlargements made (a ball may be enlarged in several rounds)
  int left_short = 0;           // balls still short when the rounds ran out (max_loose_fraction)
  std::int64_t steps = 0;
};
// Step 6: grows each ball with fewer than p.min_contacts contacts (a rattler) to the largest
// ball its cage holds, moved to that place (protocol/cage_fit.hpp), at most by
// p.enlarge_factor per round, and re-equilibrates, until none is left. When
// p.max_enlarge_rounds run out it stops with left_short > 0 if at most p.max_loose_fraction
// of the balls are short, and throws naming prepare.max_enlarge_rounds otherwise.
EnlargeReport enlarge_loose_balls(Engine& engine, const PrepareSettings& p,
                                  const PrepareLog& log = {});

struct PrepareReport {
  ReductionReport reduction;
  EnlargeReport enlarge;
  EquilibriumReport finish;
  std::string finish_mode;
  int alternations = 0;              // reduction + enlargement rounds after the first pass
  double isotropic_stress = 0;       // Pa, before bonding
  double coordination = 0;           // 2 contacts / balls, before bonding
  double solid_fraction = 0;         // mean of the two measurement spheres (SPEC 8), before bonding
  double sphere_coordination = 0;    // mean of the two measurement spheres
  int min_contacts_found = 0;        // smallest contact count of any ball at the end
  int balls_below_min_contacts = 0;  // balls with fewer than min_contacts at the end
  double wall_time_s = 0;
};
// Steps 4-6 (frictionless equilibrium is kept from the pack stage: ball and wall friction 0).
PrepareReport prepare_specimen(Engine& engine, const Scene& scene, const PrepareLog& log = {});
// Step 8, after bonding: "remove-lateral" deletes the lateral wall and settles;
// "isotropic-servo" servo-controls every wall to the confining stress until equilibrium.
EquilibriumReport finish_specimen(Engine& engine, const Scene& scene);

}  // namespace dem
