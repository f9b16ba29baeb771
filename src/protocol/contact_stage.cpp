#include "protocol/contact_stage.hpp"

namespace dem {

ContactStageReport install_contact_model(Engine& engine, const Scene& scene, const BallLaw& law) {
  ContactStageReport report;
  report.model = scene.contact.model;
  report.film = scene.contact.film.enabled;
  // A plain linear scene keeps its packing law, and with it the shear history of the pack.
  if (std::holds_alternative<LinearLaw>(law))
    engine.set_friction(scene.material.friction);
  else
    engine.set_ball_law(law);
  if (scene.bonds.enabled) {
    report.bonds_made = engine.bond_contacts();
    if (scene.bonds.remove_fraction > 0)
      report.bonds_removed = engine.remove_bonds(scene.bonds.remove_fraction, scene.bonds.seed);
  }
  return report;
}

}  // namespace dem
